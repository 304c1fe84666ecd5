// Writing a file so that a failure leaves nothing behind (README: no partial
// output): the caller writes the temporary path, which lies beside the
// target and keeps its extension (writers that pick the format by extension
// need it), then commit() renames it into place. Destroyed uncommitted, it
// removes the temporary file. A target that exists and is not a regular file
// (a device, a FIFO) is refused up front: the rename would replace it. The
// one rule for every file the library writes (.ism, OBJ, glTF, images).
#pragma once

#include "memory.hpp"

namespace iseam {

class AtomicFile {
public:
    explicit AtomicFile(string path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const string& path() const { return path_; }
    const string& temporary() const { return tmp_; }
    // Renames the temporary file into place (ISEAM_STATUS_IO_ERROR naming the path).
    void commit();

private:
    string path_, tmp_;
    bool committed_ = false;
};

// The whole of data as the file at path, through an AtomicFile.
void write_file_atomically(const string& path, const void* data, size_t size);

// The whole file at path (its reading counterpart; stdio unbuffered, read
// straight into the vector).
vector<uint8_t> read_whole_file(const char* path);

}  // namespace iseam
