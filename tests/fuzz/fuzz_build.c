/* The build from small arrays (iseam_atlas_build): up to 24 vertices and 24
 * facets of 2 to 6 corners, indices sometimes out of range or repeated,
 * positions and UVs mostly small integers and halves (so that many inputs
 * are grid-preserving and get deep into the stages) and sometimes any double
 * (NaN, infinities, huge, tiny, denormal); every option drawn too. An input
 * that builds must be seamless: random texels in [0, 1), stitched, have seam
 * error at most 1e-5 under the atlas's filter (DESIGN §8), else the harness
 * aborts. Not exactly 0: iseam_seam_error locates each side's point by
 * interpolating that side's UVs in doubles and samples a float image, so
 * equal texels can differ by a rounding step (2^-24 seen); a real seam
 * differs by about the random texels' spread, 0.1 or more. */
#include "fuzz_common.h"

#include <math.h>

static double take_number(fuzz_bytes* b, double step, int range) {
    const unsigned kind = (unsigned)fuzz_take(b, 1);
    if (kind < 200) return step * (double)((int)(kind % (2 * range + 1)) - range);
    if (kind < 230) {  /* any double, bit for bit */
        uint64_t bits = fuzz_take(b, 8);
        double d;
        memcpy(&d, &bits, sizeof d);
        return d;
    }
    if (kind < 245) return step * (double)((int)(kind % 7) - 3) + ldexp((double)(int8_t)fuzz_take(b, 1), -30);
    return kind & 1 ? 1e300 : 1e-300;
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    fuzz_bytes b = {data, size, 0};
    const uint32_t nv = 1 + (uint32_t)(fuzz_take(&b, 1) % 24), nf = 1 + (uint32_t)(fuzz_take(&b, 1) % 24);
    const unsigned flags = (unsigned)fuzz_take(&b, 2);
    double positions[3 * 24];
    uint32_t sizes[24], corners[24 * 6];
    double uvs[2 * 24 * 6];
    uint32_t f, c, total = 0;
    iseam_mesh_desc d;
    iseam_build_options o;
    iseam_atlas* atlas = NULL;
    iseam_status s;

    for (c = 0; c < 3 * nv; ++c) positions[c] = take_number(&b, 1.0, 4);
    for (f = 0; f < nf; ++f) {
        sizes[f] = 2 + (uint32_t)(fuzz_take(&b, 1) % 5);
        for (c = 0; c < sizes[f]; ++c, ++total) {
            corners[total] = (uint32_t)(fuzz_take(&b, 1) % (nv + 1));
            uvs[2 * total] = take_number(&b, 0.5, 8);
            uvs[2 * total + 1] = take_number(&b, 0.5, 8);
        }
    }
    iseam_mesh_desc_init(&d);
    d.positions = positions;
    d.vertex_count = nv;
    d.facet_sizes = (flags & 1) ? sizes : NULL;
    if (!(flags & 1))
        for (f = 0; f < nf; ++f) sizes[f] = 3;
    d.corners = corners;
    d.facet_count = nf;
    d.uvs = (flags & 2) ? uvs : NULL;
    if (!(flags & 1) && 3 * nf > total) return 0; /* triangles need 3 corners each from the arrays */

    iseam_build_options_init(&o);
    o.filter = (iseam_filter)((flags >> 2) & 3);
    o.scale = (flags >> 4) & 7; /* 0 = automatic */
    o.max_size = 512;
    o.max_memory = 64u << 20;
    o.coalesce = !((flags >> 7) & 1);
    o.firewalls = !((flags >> 8) & 1);
    o.rotate_charts = !((flags >> 9) & 1);
    o.power_of_two = (flags >> 10) & 1;
    o.square = (flags >> 11) & 1;
    o.threads = 1 + ((flags >> 12) & 1);
    s = iseam_atlas_build(&d, &o, &atlas);
    fuzz_check_status(s, "iseam_atlas_build");
    if (s == ISEAM_STATUS_OK) {
        const uint32_t w = iseam_atlas_width(atlas), h = iseam_atlas_height(atlas);
        iseam_image image;
        iseam_mesh_desc am;
        iseam_seam_error_result err;
        uint64_t seed = size;
        size_t i;
        float* px = malloc((size_t)w * h * sizeof(float));
        if (!px) abort();
        for (i = 0; i < (size_t)w * h; ++i) {
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            px[i] = (float)(seed >> 40) / 16777216.0f;
        }
        image.data = px, image.width = w, image.height = h, image.channels = 1;
        image.format = ISEAM_FORMAT_FLOAT32, image.row_pitch = 0;
        if (iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &image, NULL) != ISEAM_STATUS_OK) abort();
        if (iseam_atlas_get_mesh(atlas, &am) != ISEAM_STATUS_OK) abort();
        if (iseam_seam_error(&am, &image, iseam_atlas_filter(atlas), NULL, &err) != ISEAM_STATUS_OK) abort();
        if (!(err.max_error <= 1e-5)) {
            fprintf(stderr, "seam error %g after stitching (%s, %u x %u, scale %u, %zu seam edges)\n", err.max_error,
                    iseam_filter_name(iseam_atlas_filter(atlas)), w, h, iseam_atlas_scale(atlas), err.seam_edges);
            abort();
        }
        free(px);
        iseam_atlas_destroy(atlas);
    }
    return 0;
}
