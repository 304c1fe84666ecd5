// Image files through OpenImageIO. Pixels travel as raw channel values: alpha
// is kept unassociated (OpenImageIO would otherwise premultiply on read and
// divide on write, changing the bits that stitching copies), and a file is
// written only in a format that holds the image's channels and type without
// loss, so that a stitched texture stays stitched on disk.
#include "io/image_io.hpp"

#include "atomic_file.hpp"

#include "error.hpp"
#include "run/downsample.hpp"  // the sizes of MIP levels

#include <OpenImageIO/imageio.h>

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <memory>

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

const Capability* capability_of(const string& format_name) {
    for (const Capability& c : kCapabilities)
        if (format_name == c.format_name) return &c;
    return nullptr;
}

// That a file of cap's kind holds image's channels and type exactly.
void check_holds(const string& path, const Capability& cap, const ImageView& image) {
    ISEAM_CHECK(image.format >= ISEAM_FORMAT_UINT8 && image.format <= ISEAM_FORMAT_FLOAT32 && cap.types[image.format],
                ISEAM_STATUS_INVALID_ARGUMENT,
                "%s: %s files cannot hold %s pixels exactly (.tif holds every type, .exr half and float, .png uint8 "
                "and uint16)",
                path.c_str(), cap.format_name, name_of(image.format));
    ISEAM_CHECK(image.channels >= 1 && image.channels <= 4 && cap.channels[image.channels],
                ISEAM_STATUS_INVALID_ARGUMENT, "%s: %s files cannot hold %u channels", path.c_str(), cap.format_name,
                image.channels);
}

// An open ImageOutput of path: its pixel writes, and the failure that names
// the file (the output is dropped first, so the temporary file can go).
struct Writer {
    const string& path;
    std::unique_ptr<OIIO::ImageOutput>& out;

    [[noreturn]] void failed(const char* what) {
        string why = out->geterror().c_str();
        out.reset();
        fail(ISEAM_STATUS_IO_ERROR,
             format("%s: %s: %s", path.c_str(), what, why.empty() ? std::strerror(errno) : why.c_str()));
    }
    void write(const ImageView& image, uint32_t level = 0) {
        const size_t pitch = image.row_pitch ? image.row_pitch : size_t(image.width) * image.pixel_size();
        if (!out->write_image(type_of(image.format), image.data, OIIO::AutoStride, OIIO::stride_t(pitch)))
            failed(level ? format("write failed at MIP level %u", level).c_str() : "write failed");
    }
};

// maketx's tile size.
constexpr int kTile = 64;

string lowercase(string s) {
    for (char& c : s)
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    return s;
}

}  // namespace

Image read_image(const string& path) { return read_image_level(path, 0); }

Image read_image_level(const string& path, uint32_t level) {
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
    if (level > 0 && !in->seek_subimage(0, int(std::min<uint32_t>(level, INT32_MAX)))) {
        in->geterror();  // the failed seek's message: ours names the levels instead
        uint32_t levels = 1;
        while (levels < 64 && in->seek_subimage(0, int(levels))) ++levels;
        in->geterror();
        in->close();
        fail(ISEAM_STATUS_INVALID_ARGUMENT,
             levels == 1 ? format("%s: has no MIP level %u: the file has 1 level (it is not MIP-mapped)", path.c_str(),
                                  level)
                         : format("%s: has no MIP level %u: the file has %u levels (0 to %u)", path.c_str(), level,
                                  levels, levels - 1));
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
    // read_image() takes the level again: the one sought, not 0.
    const bool ok = in->read_image(0, int(level), 0, int(img.channels), type_of(img.format), img.pixels.data());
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
    const Capability* cap = capability_of(fmt);
    ISEAM_CHECK(cap != nullptr, ISEAM_STATUS_INVALID_ARGUMENT,
                "%s: writing %s files is not supported (use .png, .tif, .exr, .tga, .sgi, .bmp or .pnm)",
                path.c_str(), fmt.c_str());
    check_holds(path, *cap, image);

    OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels), type_of(image.format));
    spec.attribute("oiio:UnassociatedAlpha", 1);
    Writer writer{path, out};
    if (!out->open(tmp.c_str(), spec)) writer.failed("cannot open for writing");
    writer.write(image);
    if (!out->close()) writer.failed("write failed");
    out.reset();
    file.commit();
}

void write_mip_chain(const string& path, const ImageView* levels, uint32_t count) {
    const string ext = lowercase(extension_of(path));
    const bool exr = ext == ".exr";
    ISEAM_CHECK(exr || ext == ".tif" || ext == ".tiff" || ext == ".tx", ISEAM_STATUS_INVALID_ARGUMENT,
                "%s: a MIP chain is written as a tiled, MIP-mapped TIFF (.tx, .tif, .tiff) or OpenEXR (.exr) file, "
                "not '%s'%s",
                path.c_str(), ext.empty() ? "(no extension)" : ext.c_str(),
                ext == ".png" ? "; one PNG per level is the other way (iseam stitch --mip-dir)" : "");
    ISEAM_CHECK(count >= 1, ISEAM_STATUS_INVALID_ARGUMENT, "%s: a MIP chain of 0 levels (at least level 0)",
                path.c_str());
    const ImageView& l0 = levels[0];
    const uint32_t full = mip_level_count(l0.width, l0.height);
    ISEAM_CHECK(count <= full, ISEAM_STATUS_INVALID_ARGUMENT,
                "%s: %u MIP levels, but a %ux%u image has a chain of %u (down to 1x1)", path.c_str(), count,
                l0.width, l0.height, full);
    for (uint32_t l = 1; l < count; ++l) {
        const ImageView& v = levels[l];
        const uint32_t w = mip_side(l0.width, l), h = mip_side(l0.height, l);
        ISEAM_CHECK(v.width == w && v.height == h, ISEAM_STATUS_SIZE_MISMATCH,
                    "%s: MIP level %u is %ux%u, but level %u of a %ux%u image is %ux%u (max(1, side >> %u))",
                    path.c_str(), l, v.width, v.height, l, l0.width, l0.height, w, h, l);
        ISEAM_CHECK(v.channels == l0.channels && v.format == l0.format, ISEAM_STATUS_SIZE_MISMATCH,
                    "%s: MIP level %u has %u %s channels, but level 0 has %u %s channels", path.c_str(), l,
                    v.channels, name_of(v.format), l0.channels, name_of(l0.format));
    }
    // OpenEXR's MIP-mapped files have every level down to 1x1: a shorter chain
    // would leave levels whose tiles are missing, which readers fail on.
    ISEAM_CHECK(!exr || count == full, ISEAM_STATUS_INVALID_ARGUMENT,
                "%s: an OpenEXR MIP map holds every level down to 1x1 (%u for %ux%u), not %u; give the whole chain "
                "or write .tx / .tif, which hold any number",
                path.c_str(), full, l0.width, l0.height, count);
    const Capability& cap = *capability_of(exr ? "openexr" : "tiff");
    check_holds(path, cap, l0);

    AtomicFile file(path);
    const string& tmp = file.temporary();
    auto out = OIIO::ImageOutput::create(tmp.c_str());
    if (!out) {
        string why = OIIO::geterror().c_str();
        fail(ISEAM_STATUS_IO_ERROR, format("%s: no %s writer in this OpenImageIO: %s", path.c_str(),
                                           exr ? "OpenEXR" : "TIFF", why.c_str()));
    }
    // maketx's layout; TIFF keeps levels as reduced-resolution subimages,
    // which "textureformat" makes readers see as MIP levels.
    const OIIO::ImageOutput::OpenMode next =
        out->supports("mipmap") ? OIIO::ImageOutput::AppendMIPLevel : OIIO::ImageOutput::AppendSubimage;
    Writer writer{path, out};
    for (uint32_t l = 0; l < count; ++l) {
        const ImageView& v = levels[l];
        OIIO::ImageSpec spec(int(v.width), int(v.height), int(v.channels), type_of(v.format));
        spec.tile_width = kTile;
        spec.tile_height = kTile;
        spec.tile_depth = 1;
        spec.attribute("oiio:UnassociatedAlpha", 1);
        spec.attribute("compression", "zip");
        spec.attribute("planarconfig", "contig");
        spec.attribute("textureformat", "Plain Texture");
        spec.attribute("wrapmodes", "clamp,clamp");
        spec.attribute("fovcot", float(double(l0.width) / double(l0.height)));
        if (!out->open(tmp.c_str(), spec, l == 0 ? OIIO::ImageOutput::Create : next))
            writer.failed(format("cannot write MIP level %u", l).c_str());
        writer.write(v, l);
    }
    if (!out->close()) writer.failed("write failed");
    out.reset();
    file.commit();
}

}  // namespace iseam::io
