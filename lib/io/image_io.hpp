// Image files through OpenImageIO.
#pragma once

#include "types.hpp"

#include "memory.hpp"

namespace iseam::io {

struct Image {
    vector<uint8_t> pixels;  // tightly packed, row 0 = top row of the file
    uint32_t width = 0, height = 0, channels = 0;
    iseam_format format = ISEAM_FORMAT_UINT8;
};

// Keeps 1..4 channels (more are dropped) and the format (8 / 16 bit, half,
// float; anything else becomes float). Throws ISEAM_STATUS_IO_ERROR naming the file.
Image read_image(const string& path);

// Format chosen by extension; temporary file + rename, nothing left on failure.
void write_image(const string& path, const ImageView& image);

}  // namespace iseam::io
