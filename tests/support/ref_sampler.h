/* The oracle's own sampler: DESIGN §2's filters written a second time,
 * independently of lib/tools/sampler.cpp (kernels as functions of the distance to
 * each texel, in double), so that a bug in the library's sampler cannot hide a
 * seam. Texel (i, j), j from the bottom, sits at (i, j) for bilinear/bicubic and
 * at (i+½, j+½) for nearest/biquadratic; memory row = height-1-j; indices clamp
 * to the image. */
#ifndef ISEAM_TESTS_REF_SAMPLER_H
#define ISEAM_TESTS_REF_SAMPLER_H

#include "iseam/iseam.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Channel c of texel (i, j) (clamped) in normalised units: uint8 / 255,
 * uint16 / 65535, half and float as is. */
double rs_texel(const iseam_image* image, long i, long j, uint32_t c);

/* Writes image->channels doubles to out. */
void rs_sample(const iseam_image* image, iseam_filter filter, double x, double y, double* out);

#ifdef __cplusplus
}
#endif

#endif
