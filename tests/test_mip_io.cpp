// MIP chains in files (issue 13): iseam_image_write_mip_chain() and
// iseam_image_read_level() through the public API. Random chains (uint8 RGBA,
// half, float; a non-square, non-power-of-two level 0 of 96x40; .tx, .tif,
// .exr) are written, then every level is read back through the library and
// directly through OpenImageIO's ImageInput, and must hold the same texels;
// the .tx is opened with OpenImageIO's TextureSystem, as a renderer would,
// which must see the resolution, every MIP level and the texels (texture()
// lookups at texel centres). Bad chains, extensions and paths fail naming
// what is wrong and leave no file behind.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <dirent.h>
#include <ftw.h>
#include <sys/stat.h>
#include <unistd.h>

#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include "iseam/iseam.h"

// cmocka last: its fail() macro would rename std::ios::fail().
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

namespace {

std::string g_dir;

std::string path(const char* name) { return g_dir + "/" + name; }

int remove_entry(const char* p, const struct stat*, int, struct FTW*) { return remove(p); }

int setup(void**) {
    const char* tmp = getenv("TMPDIR");
    std::string templ = std::string(tmp ? tmp : "/tmp") + "/iseam-test-mip-io.XXXXXX";
    std::vector<char> buf(templ.begin(), templ.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data())) return -1;
    g_dir = buf.data();
    return 0;
}

int teardown(void**) { return nftw(g_dir.c_str(), remove_entry, 16, FTW_DEPTH | FTW_PHYS); }

// The names in the test directory, sorted (to see that nothing was left).
std::string entries() {
    std::vector<std::string> names;
    DIR* d = opendir(g_dir.c_str());
    assert_non_null(d);
    while (dirent* e = readdir(d))
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) names.push_back(e->d_name);
    closedir(d);
    std::sort(names.begin(), names.end());
    std::string all;
    for (const std::string& n : names) all += n + " ";
    return all;
}

uint32_t side_of_level(uint32_t side, uint32_t level) { return (side >> level) ? side >> level : 1u; }

uint32_t full_chain(uint32_t w, uint32_t h) {
    uint32_t n = 0;
    for (uint32_t m = w > h ? w : h; m; m >>= 1) ++n;
    return n;
}

// A chain of `count` levels of random texels (every level independent: the
// file functions store whatever they are given). pad: extra bytes per row of
// odd levels, so that row pitches other than the packed one are written too.
struct Chain {
    std::vector<std::vector<uint8_t>> pixels;
    std::vector<iseam_image> levels;
};

Chain random_chain(uint32_t w, uint32_t h, uint32_t channels, iseam_format format, uint32_t count, uint32_t seed,
                   size_t pad = 0) {
    Chain c;
    uint32_t state = seed * 2654435761u + 1u;
    auto next = [&] {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        return state;
    };
    const size_t texel = channels * iseam_format_size(format);
    c.pixels.resize(count);
    c.levels.resize(count);
    for (uint32_t l = 0; l < count; ++l) {
        iseam_image& img = c.levels[l];
        img.width = side_of_level(w, l);
        img.height = side_of_level(h, l);
        img.channels = channels;
        img.format = format;
        img.row_pitch = img.width * texel + (l % 2 ? pad : 0);
        std::vector<uint8_t>& px = c.pixels[l];
        px.assign(img.row_pitch * img.height, 0xAB);
        for (uint32_t y = 0; y < img.height; ++y)
            for (uint32_t x = 0; x < img.width * channels; ++x) {
                uint8_t* p = px.data() + y * img.row_pitch + x * iseam_format_size(format);
                const uint32_t r = next();
                if (format == ISEAM_FORMAT_UINT8) {
                    *p = uint8_t(r >> 24);
                } else if (format == ISEAM_FORMAT_UINT16) {
                    const uint16_t v = uint16_t(r >> 16);
                    memcpy(p, &v, 2);
                } else if (format == ISEAM_FORMAT_HALF) {
                    // A finite half in [0, 2): sign 0, exponent < 16, any mantissa.
                    const uint16_t v = uint16_t(((r >> 16) & 0x3ff) | (((r >> 26) % 16) << 10));
                    memcpy(p, &v, 2);
                } else {
                    const float v = float(r >> 8) / float(1 << 24) * 4.0f - 2.0f;
                    memcpy(p, &v, 4);
                }
            }
        img.data = px.data();
    }
    return c;
}

// The texels of level l of c, packed (what a read gives).
std::vector<uint8_t> packed(const Chain& c, uint32_t l) {
    const iseam_image& img = c.levels[l];
    const size_t row = img.width * img.channels * iseam_format_size(img.format);
    std::vector<uint8_t> out(row * img.height);
    for (uint32_t y = 0; y < img.height; ++y) memcpy(&out[y * row], &c.pixels[l][y * img.row_pitch], row);
    return out;
}

// The type a file gives back: TIFF holds half as float (exactly).
iseam_format read_format(iseam_format written, const char* ext) {
    return written == ISEAM_FORMAT_HALF && strcmp(ext, ".exr") != 0 ? ISEAM_FORMAT_FLOAT32 : written;
}

float half_to_float(uint16_t h) {
    const uint32_t sign = uint32_t(h >> 15) << 31, exp = (h >> 10) & 0x1f, man = h & 0x3ff;
    float f;
    if (exp == 0) f = std::ldexp(float(man), -24);
    else if (exp == 31) f = man ? NAN : INFINITY;
    else f = std::ldexp(float(man | 0x400), int(exp) - 25);
    return sign ? -f : f;
}

// Level l of the chain as the file should give it back, in `as`.
std::vector<uint8_t> expected(const Chain& c, uint32_t l, iseam_format as) {
    std::vector<uint8_t> px = packed(c, l);
    if (as == c.levels[l].format) return px;
    // half written to TIFF: float values.
    std::vector<uint8_t> out(px.size() * 2);
    for (size_t i = 0; i < px.size() / 2; ++i) {
        uint16_t h;
        memcpy(&h, &px[2 * i], 2);
        const float f = half_to_float(h);
        memcpy(&out[4 * i], &f, 4);
    }
    return out;
}

OIIO::TypeDesc oiio_type(iseam_format f) {
    switch (f) {
        case ISEAM_FORMAT_UINT8: return OIIO::TypeDesc::UINT8;
        case ISEAM_FORMAT_UINT16: return OIIO::TypeDesc::UINT16;
        case ISEAM_FORMAT_HALF: return OIIO::TypeDesc::HALF;
        default: return OIIO::TypeDesc::FLOAT;
    }
}

void expect_status(iseam_status got, iseam_status want, const char* text) {
    if (got != want || !strstr(iseam_last_error(), text)) {
        fprintf(stderr, "expected %s mentioning '%s', got %s: %s\n", iseam_status_name(want), text,
                iseam_status_name(got), iseam_last_error());
        fail();
    }
}

// Writes c to name, then reads every level back through the library and
// through OpenImageIO itself; the texels must be those written, the file must
// have exactly c's levels, and its levels must be laid out as maketx does.
void round_trip(const Chain& c, const char* name) {
    const std::string p = path(name);
    const uint32_t count = uint32_t(c.levels.size());
    const char* ext = strrchr(name, '.');
    assert_int_equal(iseam_image_write_mip_chain(p.c_str(), c.levels.data(), count), ISEAM_STATUS_OK);
    const iseam_format as = read_format(c.levels[0].format, ext);

    for (uint32_t l = 0; l < count; ++l) {
        iseam_image got;
        memset(&got, 0, sizeof got);
        if (iseam_image_read_level(p.c_str(), l, &got) != ISEAM_STATUS_OK) {
            fprintf(stderr, "%s level %u: %s\n", name, l, iseam_last_error());
            fail();
        }
        assert_int_equal(got.width, c.levels[l].width);
        assert_int_equal(got.height, c.levels[l].height);
        assert_int_equal(got.channels, c.levels[l].channels);
        assert_int_equal(got.format, as);
        const std::vector<uint8_t> want = expected(c, l, as);
        assert_int_equal(got.row_pitch * got.height, want.size());
        assert_memory_equal(got.data, want.data(), want.size());
        iseam_free(got.data);
    }
    // Level 0 is what iseam_image_read() gives.
    iseam_image first;
    memset(&first, 0, sizeof first);
    assert_int_equal(iseam_image_read(p.c_str(), &first), ISEAM_STATUS_OK);
    assert_int_equal(first.width, c.levels[0].width);
    assert_memory_equal(first.data, expected(c, 0, as).data(), first.row_pitch * first.height);
    iseam_free(first.data);
    // One past the last level: an error naming the levels there are.
    iseam_image none;
    memset(&none, 0, sizeof none);
    char text[64];
    snprintf(text, sizeof text, "has %u levels (0 to %u)", count, count - 1);
    if (count > 1) expect_status(iseam_image_read_level(p.c_str(), count, &none), ISEAM_STATUS_INVALID_ARGUMENT, text);
    assert_null(none.data);

    // OpenImageIO's own reader, raw channel values (alpha unassociated).
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(p, &config);
    assert_non_null(in.get());
    uint32_t levels = 0;
    while (in->seek_subimage(0, int(levels))) {
        const OIIO::ImageSpec& spec = in->spec();
        assert_true(levels < count);
        assert_int_equal(spec.width, int(c.levels[levels].width));
        assert_int_equal(spec.height, int(c.levels[levels].height));
        assert_int_equal(spec.nchannels, int(c.levels[levels].channels));
        assert_int_equal(spec.tile_width, 64);
        assert_int_equal(spec.tile_height, 64);
        assert_string_equal(spec.get_string_attribute("textureformat").c_str(), "Plain Texture");
        assert_string_equal(spec.get_string_attribute("wrapmodes").c_str(), "clamp,clamp");
        const std::vector<uint8_t> want = expected(c, levels, as);
        std::vector<uint8_t> px(want.size());
        assert_true(in->read_image(0, int(levels), 0, spec.nchannels, oiio_type(as), px.data()));
        assert_memory_equal(px.data(), want.data(), want.size());
        ++levels;
    }
    in->geterror();
    assert_int_equal(levels, count);
    assert_false(in->seek_subimage(1, 0));  // levels, not subimages
    in->geterror();
    in->close();
}

void uint8_rgba_chains_round_trip(void**) {
    const Chain c = random_chain(96, 40, 4, ISEAM_FORMAT_UINT8, full_chain(96, 40), 1, 3);
    assert_int_equal(c.levels.size(), 7u);  // 96x40 48x20 24x10 12x5 6x2 3x1 1x1
    round_trip(c, "rgba.tx");
    round_trip(c, "rgba.tif");
    // Part of a chain: TIFF holds any number of levels.
    const Chain part = random_chain(96, 40, 4, ISEAM_FORMAT_UINT8, 3, 2);
    round_trip(part, "part.tiff");
    // A chain of one level is a tiled texture.
    const Chain one = random_chain(5, 3, 2, ISEAM_FORMAT_UINT16, 1, 3);
    round_trip(one, "one.tx");
}

void float_and_half_chains_round_trip(void**) {
    const Chain f = random_chain(96, 40, 4, ISEAM_FORMAT_FLOAT32, full_chain(96, 40), 4, 8);
    round_trip(f, "float.exr");
    round_trip(f, "float.tx");
    const Chain h = random_chain(40, 96, 3, ISEAM_FORMAT_HALF, full_chain(40, 96), 5);
    round_trip(h, "half.exr");
    round_trip(h, "half.tif");  // read back as float, exactly
    const Chain g = random_chain(130, 1, 1, ISEAM_FORMAT_UINT16, full_chain(130, 1), 6);
    round_trip(g, "line.tx");  // 130x1 down to 1x1: one side stays 1
}

// What a renderer sees: OpenImageIO's TextureSystem opens the .tx as a
// MIP-mapped texture, every level with its size and texels, and a closest
// texture() lookup at a texel centre of level 0 returns that texel.
void texture_system_reads_the_tx(void**) {
    const Chain c = random_chain(96, 40, 4, ISEAM_FORMAT_UINT8, full_chain(96, 40), 7);
    const std::string p = path("renderer.tx");
    assert_int_equal(iseam_image_write_mip_chain(p.c_str(), c.levels.data(), uint32_t(c.levels.size())),
                     ISEAM_STATUS_OK);

    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
    assert_non_null(ts);
    ts->attribute("automip", 0);           // levels from the file only
    ts->attribute("unassociatedalpha", 1);  // raw texels, as written
    const OIIO::ustring name(p);
    int resolution[2] = {0, 0};
    assert_true(ts->get_texture_info(name, 0, OIIO::ustring("resolution"), OIIO::TypeDesc(OIIO::TypeDesc::INT, 2),
                                     resolution));
    assert_int_equal(resolution[0], 96);
    assert_int_equal(resolution[1], 40);
    const char* fmt = nullptr;
    assert_true(ts->get_texture_info(name, 0, OIIO::ustring("textureformat"), OIIO::TypeDesc::STRING, &fmt));
    assert_string_equal(fmt, "Plain Texture");
    int channels = 0;
    assert_true(ts->get_texture_info(name, 0, OIIO::ustring("channels"), OIIO::TypeDesc::INT, &channels));
    assert_int_equal(channels, 4);

    OIIO::ImageCache* ic = ts->imagecache();
    assert_non_null(ic);
    OIIO::TextureOpt opt;
    for (uint32_t l = 0; l < c.levels.size(); ++l) {
        const OIIO::ImageSpec* spec = ic->imagespec(name, 0, int(l));
        assert_non_null(spec);
        assert_int_equal(spec->width, int(c.levels[l].width));
        assert_int_equal(spec->height, int(c.levels[l].height));
        const std::vector<uint8_t> want = packed(c, l);
        std::vector<uint8_t> got(want.size());
        assert_true(ts->get_texels(name, opt, int(l), 0, spec->width, 0, spec->height, 0, 1, 0, 4,
                                   OIIO::TypeDesc::UINT8, got.data()));
        assert_memory_equal(got.data(), want.data(), want.size());
    }
    assert_null(ic->imagespec(name, 0, int(c.levels.size())));
    ic->geterror();

    // texture(): closest texel of level 0, no blur, zero derivatives. OIIO's
    // t runs down the image (row 0 at t = 0), like iseam's memory rows.
    opt.interpmode = OIIO::TextureOpt::InterpClosest;
    opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
    opt.swrap = opt.twrap = OIIO::TextureOpt::WrapClamp;
    const std::vector<uint8_t> l0 = packed(c, 0);
    for (uint32_t y = 0; y < 40; y += 3)
        for (uint32_t x = 0; x < 96; x += 5) {
            float out[4];
            assert_true(ts->texture(name, opt, (x + 0.5f) / 96.0f, (y + 0.5f) / 40.0f, 0, 0, 0, 0, 4, out));
            for (int k = 0; k < 4; ++k) assert_true(std::fabs(out[k] - l0[(y * 96 + x) * 4 + k] / 255.0f) < 1e-6f);
        }
    // Trilinear lookups with a footprint of many texels stay within the range
    // of the texels (a sanity check that coarse levels are there and read).
    opt.interpmode = OIIO::TextureOpt::InterpBilinear;
    opt.mipmode = OIIO::TextureOpt::MipModeTrilinear;
    float out[4];
    assert_true(ts->texture(name, opt, 0.5f, 0.5f, 0.5f, 0, 0, 0.5f, 4, out));
    for (int k = 0; k < 4; ++k) assert_true(out[k] >= 0.0f && out[k] <= 1.0f);
    OIIO::TextureSystem::destroy(ts);
}

// Bad chains: each fails naming what is wrong, and neither a file nor a
// temporary one is left; a file already there stays as it was.
void bad_chains_fail_and_leave_nothing(void**) {
    Chain c = random_chain(96, 40, 4, ISEAM_FORMAT_UINT8, 4, 8);
    const std::string before = entries();
    const std::string out = path("bad.tx");

    iseam_image wrong = c.levels[1];
    wrong.height = 21;  // level 1 of 96x40 is 48x20
    std::vector<uint8_t> big(48 * 21 * 4);
    wrong.data = big.data();
    wrong.row_pitch = 0;
    std::vector<iseam_image> levels = c.levels;
    levels[1] = wrong;
    expect_status(iseam_image_write_mip_chain(out.c_str(), levels.data(), 4), ISEAM_STATUS_SIZE_MISMATCH,
                  "MIP level 1 is 48x21, but level 1 of a 96x40 image is 48x20");
    levels = c.levels;
    levels[2].channels = 3;
    levels[2].row_pitch = 0;
    expect_status(iseam_image_write_mip_chain(out.c_str(), levels.data(), 4), ISEAM_STATUS_SIZE_MISMATCH,
                  "MIP level 2 has 3 uint8 channels, but level 0 has 4 uint8 channels");
    expect_status(iseam_image_write_mip_chain(out.c_str(), c.levels.data(), 0), ISEAM_STATUS_INVALID_ARGUMENT,
                  "count 0");
    const Chain whole = random_chain(96, 40, 4, ISEAM_FORMAT_UINT8, 7, 9);
    std::vector<iseam_image> eight = whole.levels;
    eight.push_back(whole.levels[6]);
    expect_status(iseam_image_write_mip_chain(out.c_str(), eight.data(), 8), ISEAM_STATUS_INVALID_ARGUMENT,
                  "8 MIP levels, but a 96x40 image has a chain of 7");
    expect_status(iseam_image_write_mip_chain(out.c_str(), nullptr, 1), ISEAM_STATUS_INVALID_ARGUMENT, "invalid");
    levels = c.levels;
    levels[3].data = nullptr;
    expect_status(iseam_image_write_mip_chain(out.c_str(), levels.data(), 4), ISEAM_STATUS_INVALID_ARGUMENT,
                  "levels[3]: no image");

    // Extensions: only the MIP-mapped formats.
    expect_status(iseam_image_write_mip_chain(path("chain.png").c_str(), c.levels.data(), 4),
                  ISEAM_STATUS_INVALID_ARGUMENT, "--mip-dir");
    expect_status(iseam_image_write_mip_chain(path("chain.frob").c_str(), c.levels.data(), 4),
                  ISEAM_STATUS_INVALID_ARGUMENT, "not '.frob'");
    expect_status(iseam_image_write_mip_chain(path("chain").c_str(), c.levels.data(), 4),
                  ISEAM_STATUS_INVALID_ARGUMENT, "(no extension)");
    // OpenEXR: half and float only, and the whole chain.
    expect_status(iseam_image_write_mip_chain(path("chain.exr").c_str(), whole.levels.data(), 7),
                  ISEAM_STATUS_INVALID_ARGUMENT, "cannot hold uint8 pixels exactly");
    const Chain f = random_chain(96, 40, 1, ISEAM_FORMAT_FLOAT32, 3, 10);
    expect_status(iseam_image_write_mip_chain(path("chain.exr").c_str(), f.levels.data(), 3),
                  ISEAM_STATUS_INVALID_ARGUMENT, "every level down to 1x1 (7 for 96x40), not 3");

    // Unwritable paths: a missing directory, a regular file as a directory.
    expect_status(iseam_image_write_mip_chain(path("no/such/dir/x.tx").c_str(), c.levels.data(), 4),
                  ISEAM_STATUS_IO_ERROR, "no/such/dir/x.tx");
    FILE* file = fopen(path("plain").c_str(), "wb");
    assert_non_null(file);
    fclose(file);
    expect_status(iseam_image_write_mip_chain(path("plain/x.exr").c_str(), f.levels.data(), 0),
                  ISEAM_STATUS_INVALID_ARGUMENT, "count 0");
    const Chain fw = random_chain(96, 40, 1, ISEAM_FORMAT_FLOAT32, 7, 11);
    expect_status(iseam_image_write_mip_chain(path("plain/x.exr").c_str(), fw.levels.data(), 7), ISEAM_STATUS_IO_ERROR,
                  "plain/x.exr");
    expect_status(iseam_image_write_mip_chain(path("plain/x.tx").c_str(), c.levels.data(), 4), ISEAM_STATUS_IO_ERROR,
                  "plain/x.tx");
    remove(path("plain").c_str());
    assert_string_equal(entries().c_str(), before.c_str());

    // A file already there is not replaced by a failed write.
    assert_int_equal(iseam_image_write_mip_chain(out.c_str(), c.levels.data(), 4), ISEAM_STATUS_OK);
    levels = c.levels;
    levels[1] = wrong;
    expect_status(iseam_image_write_mip_chain(out.c_str(), levels.data(), 4), ISEAM_STATUS_SIZE_MISMATCH,
                  "MIP level 1");
    iseam_image got;
    memset(&got, 0, sizeof got);
    assert_int_equal(iseam_image_read_level(out.c_str(), 3, &got), ISEAM_STATUS_OK);
    assert_memory_equal(got.data, packed(c, 3).data(), packed(c, 3).size());
    iseam_free(got.data);
    remove(out.c_str());
    assert_string_equal(entries().c_str(), before.c_str());
}

void read_level_errors(void**) {
    // A plain PNG has one level.
    const Chain c = random_chain(8, 8, 3, ISEAM_FORMAT_UINT8, 1, 12);
    const std::string png = path("flat.png");
    assert_int_equal(iseam_image_write(png.c_str(), &c.levels[0]), ISEAM_STATUS_OK);
    iseam_image got;
    memset(&got, 0, sizeof got);
    assert_int_equal(iseam_image_read_level(png.c_str(), 0, &got), ISEAM_STATUS_OK);
    iseam_free(got.data);
    memset(&got, 0, sizeof got);
    expect_status(iseam_image_read_level(png.c_str(), 1, &got), ISEAM_STATUS_INVALID_ARGUMENT,
                  "has no MIP level 1: the file has 1 level");
    expect_status(iseam_image_read_level(png.c_str(), UINT32_MAX, &got), ISEAM_STATUS_INVALID_ARGUMENT,
                  "has no MIP level 4294967295");
    expect_status(iseam_image_read_level(path("missing.tx").c_str(), 0, &got), ISEAM_STATUS_IO_ERROR, "cannot open");
    expect_status(iseam_image_read_level(nullptr, 0, &got), ISEAM_STATUS_INVALID_ARGUMENT, "invalid");
    assert_null(got.data);
    remove(png.c_str());
}

}  // namespace

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(uint8_rgba_chains_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(float_and_half_chains_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(texture_system_reads_the_tx, setup, teardown),
        cmocka_unit_test_setup_teardown(bad_chains_fail_and_leave_nothing, setup, teardown),
        cmocka_unit_test_setup_teardown(read_level_errors, setup, teardown),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
