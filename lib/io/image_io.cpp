// Image files through OpenImageIO. Pixels travel as raw channel values: alpha
// is kept unassociated (OpenImageIO would otherwise premultiply on read and
// divide on write, changing the bits that stitching copies), and a file is
// written only in a format that holds the image's channels and type without
// loss, so that a stitched texture stays stitched on disk.
#include "io/image_io.hpp"

#include "atomic_file.hpp"

#include "error.hpp"

#include <OpenImageIO/imageio.h>

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <limits>

namespace iseam::io {
namespace {

OIIO::TypeDesc type_of(iseam_format format) {
    switch (format) {
        case ISEAM_FORMAT_UINT8: return OIIO::TypeDesc::UINT8;
        case ISEAM_FORMAT_UINT16: return OIIO::TypeDesc::UINT16;
        case ISEAM_FORMAT_HALF: return OIIO::TypeDesc::HALF;
        default: return OIIO::TypeDesc::FLOAT;
    }
}

const char* name_of(iseam_format format) {
    switch (format) {
        case ISEAM_FORMAT_UINT8: return "uint8";
        case ISEAM_FORMAT_UINT16: return "uint16";
        case ISEAM_FORMAT_HALF: return "half";
        default: return "float32";
    }
}

// The type a file's pixels are kept in: 8 / 16 bit, half and float as they
// are, every other type (int8, uint32, double ...) as float.
iseam_format format_of(OIIO::TypeDesc type) {
    if (type == OIIO::TypeDesc::UINT8) return ISEAM_FORMAT_UINT8;
    if (type == OIIO::TypeDesc::UINT16) return ISEAM_FORMAT_UINT16;
    if (type == OIIO::TypeDesc::HALF) return ISEAM_FORMAT_HALF;
    return ISEAM_FORMAT_FLOAT32;
}

// What an OpenImageIO writer stores without loss, measured by writing and
// reading back every (channels, type) pair with OpenImageIO 2.4. TIFF keeps
// half as float (exact); PNG and SGI would round half/float to 8 bits; PNM
// and BMP store 8 bits only; EXR would round uint8/uint16 to half.
struct Capability {
    const char* format_name;  // ImageOutput::format_name()
    bool types[4];            // indexed by iseam_format
    bool channels[5];         // indexed by channel count
};

const Capability kCapabilities[] = {
    {"png", {true, true, false, false}, {false, true, true, true, true}},
    {"tiff", {true, true, true, true}, {false, true, true, true, true}},
    {"openexr", {false, false, true, true}, {false, true, true, true, true}},
    {"targa", {true, false, false, false}, {false, true, true, true, true}},
    {"sgi", {true, true, false, false}, {false, true, true, true, true}},
    {"bmp", {true, false, false, false}, {false, true, false, true, true}},
    {"pnm", {true, false, false, false}, {false, true, false, true, false}},
};

const char* const kLossyFormats[] = {"jpeg", "webp", "hdr", "jpeg2000", "heif", "gif"};

string extension_of(const string& path) {
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    if (dot == string::npos || (slash != string::npos && dot < slash) || dot + 1 == path.size()) return "";
    return path.substr(dot);
}

}  // namespace

Image read_image(const string& path) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0)
        fail(ISEAM_STATUS_IO_ERROR, format("%s: cannot open: %s", path.c_str(), std::strerror(errno)));
    ISEAM_CHECK(!S_ISDIR(st.st_mode), ISEAM_STATUS_IO_ERROR, "%s: cannot read: is a directory", path.c_str());

    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path.c_str(), &config);
    if (!in) {
        string why = OIIO::geterror().c_str();
        fail(ISEAM_STATUS_IO_ERROR, format("%s: cannot read image: %s", path.c_str(),
                                           why.empty() ? "unknown format or unreadable" : why.c_str()));
    }
    const OIIO::ImageSpec& spec = in->spec();
    ISEAM_CHECK(!spec.deep, ISEAM_STATUS_IO_ERROR, "%s: deep images are not supported", path.c_str());
    ISEAM_CHECK(spec.depth <= 1, ISEAM_STATUS_IO_ERROR, "%s: volume images (depth %d) are not supported",
                path.c_str(), spec.depth);
    ISEAM_CHECK(spec.width >= 1 && spec.height >= 1 && spec.nchannels >= 1, ISEAM_STATUS_IO_ERROR,
                "%s: empty image (%dx%d, %d channels)", path.c_str(), spec.width, spec.height, spec.nchannels);

    Image img;
    img.width = uint32_t(spec.width);
    img.height = uint32_t(spec.height);
    img.channels = uint32_t(std::min(spec.nchannels, 4));
    // Mixed per-channel types (EXR) read as float, which holds them all.
    img.format = spec.channelformats.empty() ? format_of(spec.format) : ISEAM_FORMAT_FLOAT32;
    const size_t pixel = size_t(img.channels) * format_bytes(img.format);
    ISEAM_CHECK(size_t(img.width) <= std::numeric_limits<size_t>::max() / pixel / img.height,
                ISEAM_STATUS_LIMIT_EXCEEDED, "%s: image of %ux%u is too large", path.c_str(), img.width, img.height);
    img.pixels.resize(size_t(img.width) * img.height * pixel);
    const bool ok = in->read_image(0, 0, 0, int(img.channels), type_of(img.format), img.pixels.data());
    if (!ok) {
        string why = in->geterror().c_str();
        in->close();
        fail(ISEAM_STATUS_IO_ERROR,
             format("%s: cannot read image: %s", path.c_str(), why.empty() ? "read failed" : why.c_str()));
    }
    in->close();
    return img;
}

void write_image(const string& path, const ImageView& image) {
    const string ext = extension_of(path);
    ISEAM_CHECK(!ext.empty(), ISEAM_STATUS_INVALID_ARGUMENT,
                "%s: no file extension to choose the image format by (e.g. .png, .tif, .exr)", path.c_str());
    // OpenImageIO picks the writer by extension, which the temporary name keeps.
    AtomicFile file(path);
    const string& tmp = file.temporary();

    auto out = OIIO::ImageOutput::create(tmp.c_str());
    if (!out) {
        OIIO::geterror();
        fail(ISEAM_STATUS_INVALID_ARGUMENT,
             format("%s: no image writer for '%s' files (use .png, .tif, .exr, .tga, .sgi, .bmp or .pnm)",
                    path.c_str(), ext.c_str()));
    }
    const string fmt = out->format_name();
    for (const char* lossy : kLossyFormats)
        ISEAM_CHECK(fmt != lossy, ISEAM_STATUS_INVALID_ARGUMENT,
                    "%s: %s is lossy or drops channels, which would undo the stitching; use .png, .tif or .exr",
                    path.c_str(), fmt.c_str());
    const Capability* cap = nullptr;
    for (const Capability& c : kCapabilities)
        if (fmt == c.format_name) cap = &c;
    ISEAM_CHECK(cap != nullptr, ISEAM_STATUS_INVALID_ARGUMENT,
                "%s: writing %s files is not supported (use .png, .tif, .exr, .tga, .sgi, .bmp or .pnm)",
                path.c_str(), fmt.c_str());
    ISEAM_CHECK(image.format >= ISEAM_FORMAT_UINT8 && image.format <= ISEAM_FORMAT_FLOAT32 && cap->types[image.format],
                ISEAM_STATUS_INVALID_ARGUMENT,
                "%s: %s files cannot hold %s pixels exactly (.tif holds every type, .exr half and float, .png uint8 "
                "and uint16)",
                path.c_str(), fmt.c_str(), name_of(image.format));
    ISEAM_CHECK(image.channels >= 1 && image.channels <= 4 && cap->channels[image.channels],
                ISEAM_STATUS_INVALID_ARGUMENT, "%s: %s files cannot hold %u channels", path.c_str(), fmt.c_str(),
                image.channels);

    OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), type_of(image.format));
    spec.attribute("oiio:UnassociatedAlpha", 1);
    auto failed = [&](const char* what) {
        string why = out->geterror().c_str();
        out.reset();
        fail(ISEAM_STATUS_IO_ERROR, format("%s: %s: %s", path.c_str(), what, why.empty() ? std::strerror(errno) : why.c_str()));
    };
    if (!out->open(tmp.c_str(), spec)) failed("cannot open for writing");
    const size_t pitch = image.row_pitch ? image.row_pitch : size_t(image.width) * image.pixel_size();
    if (!out->write_image(type_of(image.format), image.data, OIIO::AutoStride, OIIO::stride_t(pitch)))
        failed("write failed");
    if (!out->close()) failed("write failed");
    out.reset();
    file.commit();
}

}  // namespace iseam::io
