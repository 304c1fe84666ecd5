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

// MIP level `level` of an image file (0: the full-size image, what read_image()
// gives), kept as read_image() keeps it. A level the file does not have:
// ISEAM_STATUS_INVALID_ARGUMENT naming how many it has.
Image read_image_level(const string& path, uint32_t level);

// levels[0 .. count) as one MIP-mapped file, laid out as OpenImageIO's maketx
// lays out textures so that renderers' texture systems read it: tiled (64x64),
// zip-compressed, "textureformat" "Plain Texture", wrap modes clamp (the edge
// rule of iseam's filters); TIFF for .tif, .tiff and .tx, OpenEXR for .exr
// (which holds every level down to 1x1, so count must be the whole chain).
// Level l must be max(1, W >> l) x max(1, H >> l) of level 0 with its channels
// and format (ISEAM_STATUS_SIZE_MISMATCH naming the level), count at most the
// whole chain, the format one the file type holds exactly (as write_image()).
// Temporary file + rename, nothing left on failure.
void write_mip_chain(const string& path, const ImageView* levels, uint32_t count);

}  // namespace iseam::io
