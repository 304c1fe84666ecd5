#include "atomic_file.hpp"

#include "error.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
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
std::string temporary_name(const std::string& path) {
    const size_t slash = path.find_last_of("/\\"), dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash) || dot == slash + 1)
        return path + ".tmp-iseam";
    return path.substr(0, dot) + ".tmp-iseam" + path.substr(dot);
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(temporary_name(path_)) {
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

void write_file_atomically(const std::string& path, const void* data, size_t size) {
    AtomicFile file(path);
    {
        std::ofstream out(file.temporary(), std::ios::binary | std::ios::trunc);
        ISEAM_CHECK(out.good(), ISEAM_STATUS_IO_ERROR, "%s: cannot open for writing: %s", path.c_str(),
                    std::strerror(errno));
        out.write(static_cast<const char*>(data), std::streamsize(size));
        out.close();
        ISEAM_CHECK(out.good(), ISEAM_STATUS_IO_ERROR, "%s: write failed", path.c_str());
    }
    file.commit();
}

}  // namespace iseam
