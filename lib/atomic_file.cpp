#include "atomic_file.hpp"

#include "error.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>
#ifndef S_ISREG
#define S_ISREG(m) (((m) & S_IFMT) == S_IFREG)
#endif
#if defined(_WIN32)
#ifndef NOMINMAX
#define NOMINMAX
#endif
#include <windows.h>
#endif

namespace iseam {

namespace {

// "dir/name.ext" -> "dir/name.tmp-iseam.ext" (the extension after the last
// dot of the file name; none: the suffix is appended).
string temporary_name(const string& path) {
    const size_t slash = path.find_last_of("/\\"), dot = path.find_last_of('.');
    if (dot == string::npos || (slash != string::npos && dot < slash) || dot == slash + 1)
        return path + ".tmp-iseam";
    return path.substr(0, dot) + ".tmp-iseam" + path.substr(dot);
}

}  // namespace

AtomicFile::AtomicFile(string path) : path_(std::move(path)), tmp_(temporary_name(path_)) {
    struct stat st;
    ISEAM_CHECK(::stat(path_.c_str(), &st) != 0 || S_ISREG(st.st_mode), ISEAM_STATUS_IO_ERROR,
                "%s: exists and is not a regular file; not replacing it", path_.c_str());
}

AtomicFile::~AtomicFile() {
    if (!committed_) std::remove(tmp_.c_str());
}

void AtomicFile::commit() {
#if defined(_WIN32)
    // std::rename does not replace an existing file on Windows.
    if (!MoveFileExA(tmp_.c_str(), path_.c_str(), MOVEFILE_REPLACE_EXISTING))
        fail(ISEAM_STATUS_IO_ERROR,
             format("%s: cannot rename into place: error %lu", path_.c_str(), (unsigned long)GetLastError()));
#else
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
        fail(ISEAM_STATUS_IO_ERROR, format("%s: cannot rename into place: %s", path_.c_str(), std::strerror(errno)));
#endif
    committed_ = true;
}

void write_file_atomically(const string& path, const void* data, size_t size) {
    AtomicFile file(path);
    {
        // Unbuffered: one write straight from data, no stdio buffer.
        std::FILE* out = std::fopen(file.temporary().c_str(), "wb");
        ISEAM_CHECK(out != nullptr, ISEAM_STATUS_IO_ERROR, "%s: cannot open for writing: %s", path.c_str(),
                    std::strerror(errno));
        std::setvbuf(out, nullptr, _IONBF, 0);
        const bool written = std::fwrite(data, 1, size, out) == size;
        const bool closed = std::fclose(out) == 0;
        ISEAM_CHECK(written && closed, ISEAM_STATUS_IO_ERROR, "%s: write failed", path.c_str());
    }
    file.commit();
}

vector<uint8_t> read_whole_file(const char* path) {
    std::FILE* in = std::fopen(path, "rb");
    ISEAM_CHECK(in != nullptr, ISEAM_STATUS_IO_ERROR, "%s: cannot open: %s", path, std::strerror(errno));
    std::setvbuf(in, nullptr, _IONBF, 0);
    vector<uint8_t> data;
    size_t n = 0;
    bool failed = false;
    try {
        for (;;) {
            data.resize(n + (size_t(1) << 20));
            const size_t got = std::fread(data.data() + n, 1, data.size() - n, in);
            n += got;
            if (got == 0 || n < data.size()) break;
        }
        failed = std::ferror(in) != 0;
    } catch (...) {
        std::fclose(in);
        throw;
    }
    std::fclose(in);
    ISEAM_CHECK(!failed, ISEAM_STATUS_IO_ERROR, "%s: read failed", path);
    data.resize(n);
    return data;
}

}  // namespace iseam
