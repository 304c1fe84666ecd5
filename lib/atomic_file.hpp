// Writing a file so that a failure leaves nothing behind (README: no partial
// output): the caller writes the temporary path, which lies beside the
// target and keeps its extension (writers that pick the format by extension
// need it), then commit() renames it into place. Destroyed uncommitted, it
// removes the temporary file. A target that exists and is not a regular file
// (a device, a FIFO) is refused up front: the rename would replace it. The
// one rule for every file the library writes (.ism, OBJ, glTF, images).
#pragma once

#include <string>

namespace iseam {

class AtomicFile {
public:
    explicit AtomicFile(std::string path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::string& path() const { return path_; }
    const std::string& temporary() const { return tmp_; }
    // Renames the temporary file into place (ISEAM_STATUS_IO_ERROR naming the path).
    void commit();

private:
    std::string path_, tmp_;
    bool committed_ = false;
};

// The whole of data as the file at path, through an AtomicFile.
void write_file_atomically(const std::string& path, const void* data, size_t size);

}  // namespace iseam
