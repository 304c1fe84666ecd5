// The C++ reference stitcher (DESIGN §6). cl/stitch.cl does the same
// arithmetic in the same order; tests/test_opencl.c compares them bit for bit.
//
// Arithmetic of a weighted row (any row that is not one term of weight 1.0f):
//   * each channel of each term is converted to float: uint8 and uint16 through
//     the tables of run/tables.hpp (exactly v / 255.0f and v / 65535.0f),
//     half exactly (half.hpp), float as is; with sRGB, uint8 colour channels go
//     through the sRGB decode table instead (alpha, channel 3 of RGBA, stays
//     linear, as GL_SRGB8_ALPHA8 and *_SRGB formats do);
//   * acc = w[k0] * v[k0], then acc = acc + w[k] * v[k] in term order, each
//     product and sum rounded to float (the build uses -ffp-contract=off);
//   * uint8 / uint16: s = acc * 255.0f (65535.0f); NaN and s < 0 give 0, s
//     above the maximum gives the maximum; then round half to even (nearbyint,
//     OpenCL rint). sRGB colour channels: srgb_encode() on acc instead;
//   * half: float_to_half (round to nearest even; overflow to infinity);
//     float: acc as is. A NaN result is written as the canonical quiet NaN
//     (half 0x7e00, float 0x7fc00000): which input NaN's payload an addition
//     propagates differs between CPUs and GPUs, so results stay bit-identical.
// Copies (one term, weight exactly 1.0f) move the pixel's bytes unchanged,
// whatever the format: float NaN payloads and -0 survive.
#include "run/reference.hpp"

#include "bits.hpp"
#include "error.hpp"
#include "half.hpp"
#include "run/pixel_codec.hpp"
#include "run/tables.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace iseam {

namespace {

// IEC 61966-2-1 sRGB transfer functions, in double; the results are rounded to
// float once, into the table, so both stitch paths see identical numbers.
double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

struct Table {
    float t[kLutSize];
    Table();
};

Table::Table() {
    for (uint32_t v = 0; v < 256; ++v) {
        t[kLutUnorm8 + v] = float(v) / 255.0f;
        t[kLutSrgbDecode + v] = float(srgb_to_linear(v / 255.0));
    }
    t[kLutSrgbEncode] = -std::numeric_limits<float>::infinity();
    for (uint32_t n = 1; n < 256; ++n) t[kLutSrgbEncode + n] = float(srgb_to_linear((n - 0.5) / 255.0));
    for (uint32_t v = 0; v < 65536; ++v) t[kLutUnorm16 + v] = float(v) / 65535.0f;
    for (uint32_t b = 0, n = 0; b < kSrgbBucketCount; ++b) {
        const uint32_t bits = (kSrgbBucketFirst + b) << kSrgbBucketShift;
        float start;
        std::memcpy(&start, &bits, sizeof start);
        while (n < 255 && t[kLutSrgbEncode + n + 1] <= start) ++n;
        uint32_t cut = 1u << kSrgbBucketShift, next_bits = 0;
        if (n < 255) std::memcpy(&next_bits, &t[kLutSrgbEncode + n + 1], sizeof next_bits);
        if (n < 255 && next_bits >> kSrgbBucketShift == kSrgbBucketFirst + b)
            cut = next_bits & ((1u << kSrgbBucketShift) - 1);
        const uint32_t entry = (n << kSrgbBucketCutShift) | cut;
        std::memcpy(&t[kLutSrgbBuckets + b], &entry, sizeof entry);  // a word, not a float (tables.hpp)
    }
}

}  // namespace

const float* conversion_table() {
    static const Table table;
    return table.t;
}

namespace {


// The rows a call applies: all of a wave's, or a selection (partial re-stitch).
struct AllRows {
    static constexpr bool kScattered = false, kScatteredTexels = false;
    size_t n;
    size_t size() const { return n; }
    uint32_t operator[](size_t i) const { return uint32_t(i); }
};
struct ListedRows {
    static constexpr bool kScattered = true, kScatteredTexels = true;
    const uint32_t* rows;
    size_t n;
    size_t size() const { return n; }
    uint32_t operator[](size_t i) const { return rows[i]; }
};

// Copy rows with the pixel size known at compile time for the common sizes,
// so each copy is a load and a store rather than a call to memmove.
// The copies of a partial re-stitch (RowSelection::direct): all of them,
// their texels scattered through the image.
struct CopyList : AllRows {
    static constexpr bool kScatteredTexels = true;
};

// Copy rows dst[r] <- src[r] for the rows r of `rows`. Listed rows (partial
// re-stitch) are scattered through the wave and the image: ask for their map
// entries and, nearer, their texels ahead (hints).
template <size_t N, class Rows, class At>
void copy_rows_n(const uint32_t* dst, const uint32_t* src, const Rows& rows, At at) {
    constexpr size_t kAhead = 8;
    for (size_t i = 0; i < rows.size(); ++i) {
        if (Rows::kScattered && i + 2 * kAhead < rows.size()) {
            prefetch(&dst[rows[i + 2 * kAhead]]);
            prefetch(&src[rows[i + 2 * kAhead]]);
        }
        if (Rows::kScatteredTexels && i + kAhead < rows.size()) {
            prefetch(at(dst[rows[i + kAhead]]));
            prefetch(at(src[rows[i + kAhead]]));
        }
        std::memcpy(at(dst[rows[i]]), at(src[rows[i]]), N);
    }
}

template <class Rows, class At>
void copy_rows(const uint32_t* dst, const uint32_t* src, const Rows& rows, size_t pixel, At at) {
    switch (pixel) {
        case 1: return copy_rows_n<1>(dst, src, rows, at);
        case 2: return copy_rows_n<2>(dst, src, rows, at);
        case 4: return copy_rows_n<4>(dst, src, rows, at);
        case 8: return copy_rows_n<8>(dst, src, rows, at);
        case 16: return copy_rows_n<16>(dst, src, rows, at);
        default:
            for (size_t i = 0; i < rows.size(); ++i) std::memmove(at(dst[rows[i]]), at(src[rows[i]]), pixel);
    }
}

// Rows of any kind: weighted ones through float, single terms of weight 1 as
// bit copies.
template <class Rows, class At>
void weighted_rows(const StitchWave& wave, const Rows& rows, size_t pixel, const PixelCodec& conv, uint32_t channels,
                   At at) {
    // A weighted row is long, so few rows' loads are in flight at once and
    // each waits for its scattered sources: ask for those of a row kAhead
    // places on (a hint, as in cl/stitch.cl).
    // Listed rows are scattered through the wave too: their offsets and
    // destination further on, their sources' indices nearer, then the texels.
    constexpr size_t kAhead = 8;
    for (size_t i = 0; i < rows.size(); ++i) {
        if (Rows::kScattered && i + 4 * kAhead < rows.size()) {
            const uint32_t far = rows[i + 4 * kAhead];
            prefetch(&wave.offsets[far]);
            prefetch(&wave.dst[far]);
        }
        if (Rows::kScattered && i + 2 * kAhead < rows.size()) {
            const uint32_t near = rows[i + 2 * kAhead];
            prefetch(&wave.src[wave.offsets[near]]);
            prefetch(&wave.weights[wave.offsets[near]]);
            prefetch(at(wave.dst[near]));
        }
        if (i + kAhead < rows.size()) {
            const uint32_t ahead = rows[i + kAhead];
            for (uint32_t k = wave.offsets[ahead]; k < wave.offsets[ahead + 1]; ++k) prefetch(at(wave.src[k]));
        }
        const uint32_t r = rows[i], k0 = wave.offsets[r], k1 = wave.offsets[r + 1];
        uint8_t* out = at(wave.dst[r]);
        if (k1 - k0 == 1 && wave.weights[k0] == 1.0f) {
            std::memmove(out, at(wave.src[k0]), pixel);
            continue;
        }
        float acc[4] = {0, 0, 0, 0};
        for (uint32_t k = k0; k < k1; ++k) {
            const uint8_t* in = at(wave.src[k]);
            const float wk = wave.weights[k];
            for (uint32_t c = 0; c < channels; ++c) {
                const float term = wk * conv.decode(in, c);
                acc[c] = k == k0 ? term : acc[c] + term;
            }
        }
        for (uint32_t c = 0; c < channels; ++c) conv.encode(acc[c], out, c);
    }
}

}  // namespace

void stitch_level_reference(const StitchLevel& lv, const ImageView& image, bool srgb, const RowSelection* rows) {
    // The image was checked at the barrier (api/map_handles.hpp view_of).
    const size_t pixel = image.pixel_size();
    const size_t pitch = image.row_pitch;

    const PixelCodec conv{image.format, image.channels, srgb && image.format == ISEAM_FORMAT_UINT8,
                         conversion_table()};
    const uint32_t w = image.width;
    const bool tight = pitch == pixel * w;  // no division per texel
    auto at = [&](uint32_t index) {
        return tight ? image.data + size_t(index) * pixel
                     : image.data + size_t(index / w) * pitch + size_t(index % w) * pixel;
    };

    if (rows && rows->direct)
        return copy_rows(rows->copy_list.data(), rows->copy_list.data() + rows->copy_count(),
                         CopyList{{rows->copy_count()}}, pixel, at);
    for (size_t wv = 0; wv < lv.waves.size(); ++wv) {
        const StitchWave& wave = lv.waves[wv];
        if (rows && rows->copies[wv]) {
            copy_rows(wave.dst.data(), wave.src.data(), ListedRows{rows->wave_rows(wv), rows->wave_size(wv)}, pixel,
                      at);
        } else if (rows) {
            weighted_rows(wave, ListedRows{rows->wave_rows(wv), rows->wave_size(wv)}, pixel, conv, image.channels, at);
        } else if (wave.copies_only() && wave.src.size() == wave.dst.size()) {
            copy_rows(wave.dst.data(), wave.src.data(), AllRows{wave.dst.size()}, pixel, at);
        } else {
            weighted_rows(wave, AllRows{wave.dst.size()}, pixel, conv, image.channels, at);
        }
    }
}

}  // namespace iseam
