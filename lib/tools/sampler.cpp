// The samplers of DESIGN §2, defined once. Weights are evaluated in double and
// summed in a fixed order — rows (j increasing) outside, columns (i increasing)
// inside, each row's weighted sum multiplied by the row weight — so every caller
// gets the same value for the same point, bit for bit.
#include "tools/sampler.hpp"

#include "half.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace iseam {

namespace {

// Most texels any filter reads along one axis (bicubic: 4).
constexpr int kMaxTaps = 4;

// Texel indices and weights along one axis for a texel-space coordinate t.
// Returns the number of taps; index[k] increases with k.
int axis_weights(iseam_filter filter, double t, int* index, double* weight) {
    switch (filter) {
        case ISEAM_FILTER_NEAREST: {
            // Texel i covers [i, i+1): GL_NEAREST picks floor(t).
            index[0] = int(std::floor(t));
            weight[0] = 1.0;
            return 1;
        }
        case ISEAM_FILTER_BILINEAR: {
            // Texels on integers: tent of half-width 1.
            const double i0 = std::floor(t), g = t - i0;
            index[0] = int(i0);
            index[1] = int(i0) + 1;
            weight[0] = 1.0 - g;
            weight[1] = g;
            return 2;
        }
        case ISEAM_FILTER_BIQUADRATIC: {
            // Texels at cell centres i+½: the quadratic B-spline of texel i has
            // support (i-1, i+2). With g = t - floor(t), texels floor(t)-1 ..
            // floor(t)+1 have weights ½(1-g)², ½ + g(1-g), ½g².
            const double i0 = std::floor(t), g = t - i0, h = 1.0 - g;
            index[0] = int(i0) - 1;
            index[1] = int(i0);
            index[2] = int(i0) + 1;
            weight[0] = 0.5 * h * h;
            weight[1] = 0.5 + g * h;
            weight[2] = 0.5 * g * g;
            return 3;
        }
        case ISEAM_FILTER_BICUBIC: {
            // Texels on integers: the cubic B-spline of texel i has support
            // (i-2, i+2). With g = t - floor(t), texels floor(t)-1 .. floor(t)+2.
            const double i0 = std::floor(t), g = t - i0, h = 1.0 - g;
            const double g2 = g * g, g3 = g2 * g;
            index[0] = int(i0) - 1;
            index[1] = int(i0);
            index[2] = int(i0) + 1;
            index[3] = int(i0) + 2;
            weight[0] = h * h * h / 6.0;
            weight[1] = (3.0 * g3 - 6.0 * g2 + 4.0) / 6.0;
            weight[2] = (-3.0 * g3 + 3.0 * g2 + 3.0 * g + 1.0) / 6.0;
            weight[3] = g3 / 6.0;
            return 4;
        }
        default: return 0;
    }
}

// Keeps far-away coordinates from overflowing int: every index beyond the
// image is clamped to its edge anyway.
double clamp_coordinate(double t, uint32_t size) {
    const double limit = double(size) + 8.0;
    if (!(t > -limit)) return -limit;  // also maps NaN to the edge
    return t < limit ? t : limit;
}

}  // namespace

float texel_value(const ImageView& image, int i, int j, uint32_t c) {
    i = std::clamp(i, 0, int(image.width) - 1);
    j = std::clamp(j, 0, int(image.height) - 1);
    const size_t row = size_t(image.height) - 1 - size_t(j);  // memory row 0 is the top
    const uint8_t* p = image.data + row * image.row_pitch + size_t(i) * image.pixel_size() + c * format_bytes(image.format);
    switch (image.format) {
        case ISEAM_FORMAT_UINT8: return float(p[0]) / 255.0f;
        case ISEAM_FORMAT_UINT16: {
            uint16_t v;
            std::memcpy(&v, p, sizeof v);
            return float(v) / 65535.0f;
        }
        case ISEAM_FORMAT_HALF: {
            uint16_t v;
            std::memcpy(&v, p, sizeof v);
            return half_to_float(v);
        }
        case ISEAM_FORMAT_FLOAT32: {
            float v;
            std::memcpy(&v, p, sizeof v);
            return v;
        }
        default: return 0.0f;
    }
}

void sample(const ImageView& image, iseam_filter filter, double x, double y, float* out) {
    int ix[kMaxTaps], iy[kMaxTaps];
    double wx[kMaxTaps], wy[kMaxTaps];
    const int nx = axis_weights(filter, clamp_coordinate(x, image.width), ix, wx);
    const int ny = axis_weights(filter, clamp_coordinate(y, image.height), iy, wy);
    for (uint32_t c = 0; c < image.channels; ++c) {
        double sum = 0.0;
        for (int b = 0; b < ny; ++b) {
            double row = 0.0;
            for (int a = 0; a < nx; ++a) row += wx[a] * double(texel_value(image, ix[a], iy[b], c));
            sum += wy[b] * row;
        }
        out[c] = float(sum);
    }
}

}  // namespace iseam
