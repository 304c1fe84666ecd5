#include "ref_sampler.h"

#include <math.h>
#include <string.h>

static size_t rs_format_bytes(iseam_format f) {
    return f == ISEAM_FORMAT_UINT8 ? 1 : f == ISEAM_FORMAT_FLOAT32 ? 4 : 2;
}

double rs_texel(const iseam_image* image, long i, long j, uint32_t c) {
    const size_t bytes = rs_format_bytes(image->format);
    const size_t pitch = image->row_pitch ? image->row_pitch : (size_t)image->width * image->channels * bytes;
    const unsigned char* p;
    if (i < 0) i = 0;
    if (j < 0) j = 0;
    if (i >= (long)image->width) i = (long)image->width - 1;
    if (j >= (long)image->height) j = (long)image->height - 1;
    p = (const unsigned char*)image->data + (size_t)(image->height - 1 - (uint32_t)j) * pitch +
        ((size_t)i * image->channels + c) * bytes;
    switch (image->format) {
        case ISEAM_FORMAT_UINT8: return p[0] / 255.0;
        case ISEAM_FORMAT_UINT16: {
            uint16_t v;
            memcpy(&v, p, 2);
            return v / 65535.0;
        }
        case ISEAM_FORMAT_HALF: {
            uint16_t v;
            int e, m;
            double mag;
            memcpy(&v, p, 2);
            e = (v >> 10) & 31;
            m = v & 1023;
            if (e == 31) mag = m ? NAN : INFINITY;
            else if (e == 0) mag = ldexp(m, -24);
            else mag = ldexp(1024 + m, e - 25);
            return (v & 0x8000) ? -mag : mag;
        }
        default: {
            float v;
            memcpy(&v, p, 4);
            return v;
        }
    }
}

/* Uniform B-spline of degree n (1: tent, 2: quadratic, 3: cubic) at distance d. */
static double rs_bspline(int degree, double d) {
    const double a = fabs(d);
    switch (degree) {
        case 1: return a < 1 ? 1 - a : 0;
        case 2:
            if (a < 0.5) return 0.75 - a * a;
            if (a < 1.5) return 0.5 * (1.5 - a) * (1.5 - a);
            return 0;
        default:
            if (a < 1) return 2.0 / 3.0 - a * a + 0.5 * a * a * a;
            if (a < 2) return (2 - a) * (2 - a) * (2 - a) / 6.0;
            return 0;
    }
}

void rs_sample(const iseam_image* image, iseam_filter filter, double x, double y, double* out) {
    uint32_t c;
    if (filter == ISEAM_FILTER_NEAREST) {
        const long i = (long)floor(x), j = (long)floor(y);
        for (c = 0; c < image->channels; ++c) out[c] = rs_texel(image, i, j, c);
        return;
    }
    {
        const int degree = filter == ISEAM_FILTER_BILINEAR ? 1 : filter == ISEAM_FILTER_BIQUADRATIC ? 2 : 3;
        const double h = 0.5 * (degree + 1);                           /* support half-width */
        const double centre = filter == ISEAM_FILTER_BIQUADRATIC ? 0.5 : 0.0; /* texel i sits at i + centre */
        const long i0 = (long)ceil(x - h - centre), i1 = (long)floor(x + h - centre);
        const long j0 = (long)ceil(y - h - centre), j1 = (long)floor(y + h - centre);
        long i, j;
        for (c = 0; c < image->channels; ++c) out[c] = 0;
        for (j = j0; j <= j1; ++j) {
            const double wy = rs_bspline(degree, y - (j + centre));
            if (wy == 0) continue;
            for (i = i0; i <= i1; ++i) {
                const double w = wy * rs_bspline(degree, x - (i + centre));
                if (w == 0) continue;
                for (c = 0; c < image->channels; ++c) out[c] += w * rs_texel(image, i, j, c);
            }
        }
    }
}
