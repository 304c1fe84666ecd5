/* Stitch kernels (DESIGN section 6): one launch per wave, work-items over rows.
 * Map layout in one uint buffer per level: for a copy wave dst[rows] and
 * src[rows]; for a weighted wave dst[rows], offsets[rows + 1] (relative to the
 * wave's src), src[terms], weights[terms] (float bits). The host lays the
 * buffer out and passes each wave's bases and counts, so every position read
 * from the map lies inside it; every value read from the map (texel indices,
 * offsets) is range-checked here before it is used, so a map that was never
 * validated can at worst stitch wrong texels of this image, never touch
 * memory outside it.
 *
 * Each work-item does `per_item` consecutive rows: 1 on GPUs (coalesced), more
 * on CPUs, where a work-item is a loop iteration and a tight loop over rows is
 * what runs fast.
 *
 * Partial re-stitch (lib/run/regions.hpp): every kernel ends with `pick`,
 * `pick_base`, `picked` and `scattered`. With pick NULL a launch applies the
 * wave's rows 0 .. rows-1; otherwise the rows pick[pick_base .. pick_base +
 * picked) (indices into the wave, from the host), so that a few rows of a map
 * that stays on the device run without copying them out. A listed index
 * outside the wave is skipped. `scattered` (a partial re-stitch's launch):
 * the rows lie far apart, so the copy kernels ask for them ahead; a whole
 * wave's rows follow the map and the image in order, and there the hints
 * only cost. */
/* OpenCL's prefetch() is a no-op in PoCL; on CPU targets its clang front end
 * has the compiler builtin, which becomes a prefetch instruction. (GPUs launch
 * one row per work-item and never get here; other targets keep prefetch().) */
#if defined(__has_builtin) && (defined(__x86_64__) || defined(__aarch64__))
#if __has_builtin(__builtin_prefetch)
#define ISEAM_PREFETCH(p, bytes) __builtin_prefetch(p)
#endif
#endif
#ifndef ISEAM_PREFETCH
#define ISEAM_PREFETCH(p, bytes) prefetch(p, bytes)
#endif

#define ISEAM_PICK_PARAMS __global const uint *pick, uint pick_base, uint picked, uint scattered
ISEAM_INLINE uint iseam_items(__global const uint* pick, uint picked, uint rows) { return pick ? picked : rows; }
ISEAM_INLINE uint iseam_row(__global const uint* pick, uint pick_base, uint i) {
    return pick ? pick[pick_base + i] : i;
}

/* Listed rows are scattered through the wave and their texels through the
 * image: a work-item asks for the map entries of the row 2 * ISEAM_AHEAD
 * places on and for the texels of the row ISEAM_AHEAD places on, so that
 * several rows' cache misses overlap (hints: they read nothing). */
#define ISEAM_AHEAD 8u
/* How far the hints may look: a CPU thread runs a work-group's items one
 * after the other, so the rows ahead of an item's last ones are the next
 * item's, and hints stopped at the item's end left its first rows waiting
 * for their misses (a quarter of them at 32 rows per item). So with several
 * rows per item the hints reach to the launch's last row; with one (GPUs)
 * they stay within the item, where there are none. */
ISEAM_INLINE uint iseam_reach(uint per_item, uint end, uint items) { return per_item > 1u ? items : end; }
ISEAM_INLINE void iseam_prefetch_picked(__global const uchar* image, uint pixel, ulong texels, ulong pitch, uint width,
                                        int tight, __global const uint* map, uint dst_base, uint src_base,
                                        __global const uint* pick, uint pick_base, uint i, uint reach, uint rows) {
    if (pick && i + 2u * ISEAM_AHEAD < reach) {
        uint far = pick[pick_base + i + 2u * ISEAM_AHEAD];
        if (far < rows) {
            ISEAM_PREFETCH(map + dst_base + far, (size_t)4);
            ISEAM_PREFETCH(map + src_base + far, (size_t)4);
        }
    }
    if (i + ISEAM_AHEAD < reach) {
        uint near = iseam_row(pick, pick_base, i + ISEAM_AHEAD);
        if (near < rows) {
            uint d = map[dst_base + near], s = map[src_base + near];
            if ((ulong)d < texels)
                ISEAM_PREFETCH(image + (tight ? (ulong)d * pixel : (ulong)(d / width) * pitch + (ulong)(d % width) * pixel),
                               (size_t)pixel);
            if ((ulong)s < texels)
                ISEAM_PREFETCH(image + (tight ? (ulong)s * pixel : (ulong)(s / width) * pitch + (ulong)(s % width) * pixel),
                               (size_t)pixel);
        }
    }
}

/* Copy waves on tightly packed rows (pitch = width * pixel, the common case):
 * the image is an array of UNIT_T (the largest of 4, 2, 1 bytes dividing the
 * pixel size and the image's offset in the buffer, chosen by the host), texel
 * i is units words at i * units, and an index below `texels` is inside the
 * image (the host checks the buffer holds texels * pixel bytes). No byte
 * arithmetic and no division: this loop is a bare gather, as fast as one. */
#define ISEAM_COPY_TIGHT_KERNEL(NAME, UNIT_T)                                                                      \
    __kernel void NAME(__global UNIT_T* image, ulong base_units, ulong texels, uint units, __global const uint* map, \
                       uint dst_base, uint src_base, uint rows, uint per_item, ISEAM_PICK_PARAMS) {               \
        image += base_units;                                                                                       \
        uint first = (uint)get_global_id(0) * per_item, items = iseam_items(pick, picked, rows);                   \
        uint end = min(first + per_item, items), reach = iseam_reach(per_item, end, items);                        \
        for (uint i = first; i < end; ++i) {                                                                       \
            uint r = iseam_row(pick, pick_base, i);                                                                \
            if (r >= rows) continue;                                                                               \
            if (scattered)                                                                                         \
                iseam_prefetch_picked((__global const uchar*)image, units * (uint)sizeof(UNIT_T), texels, 0, 0, 1,  \
                                      map, dst_base, src_base, pick, pick_base, i, reach, rows);                   \
            uint d = map[dst_base + r], s = map[src_base + r];                                                     \
            if ((ulong)d >= texels || (ulong)s >= texels) continue;                                                \
            __global UNIT_T* out = image + (ulong)d * units;                                                       \
            __global const UNIT_T* in = image + (ulong)s * units;                                                  \
            if (units == 1u) {                                                                                     \
                out[0] = in[0];                                                                                    \
            } else {                                                                                               \
                for (uint u = 0; u < units; ++u) out[u] = in[u];                                                   \
            }                                                                                                      \
        }                                                                                                          \
    }

ISEAM_COPY_TIGHT_KERNEL(stitch_copy_tight_1, uchar)
ISEAM_COPY_TIGHT_KERNEL(stitch_copy_tight_2, ushort)
ISEAM_COPY_TIGHT_KERNEL(stitch_copy_tight_4, uint)

/* Copy waves with any row pitch: dst pixel <- src pixel, moved as `units`
 * words of UNIT_T (the largest of 4, 2, 1 bytes dividing the pixel size, the
 * pitch and the image's byte offset `base` in the buffer). `limit`: bytes of
 * the image from `base` on. */
#define ISEAM_COPY_KERNEL(NAME, UNIT_T)                                                                          \
    __kernel void NAME(__global uchar* image, ulong base, ulong limit, uint width, ulong texels, ulong pitch,     \
                       uint pixel, uint units, __global const uint* map, uint dst_base,                          \
                       uint src_base, uint rows, uint per_item, ISEAM_PICK_PARAMS) {                             \
        image += base;                                                                                            \
        uint first = (uint)get_global_id(0) * per_item, items = iseam_items(pick, picked, rows);                  \
        uint end = min(first + per_item, items), reach = iseam_reach(per_item, end, items);                       \
        for (uint i = first; i < end; ++i) {                                                                      \
            uint r = iseam_row(pick, pick_base, i);                                                               \
            if (r >= rows) continue;                                                                              \
            if (scattered)                                                                                        \
                iseam_prefetch_picked(image, pixel, texels, pitch, width, 0, map, dst_base, src_base, pick,       \
                                      pick_base, i, reach, rows);                                                 \
            long d = iseam_texel_offset(map[dst_base + r], width, texels, pitch, pixel, limit);                   \
            long s = iseam_texel_offset(map[src_base + r], width, texels, pitch, pixel, limit);                   \
            if (d < 0 || s < 0) continue;                                                                          \
            __global UNIT_T* out = (__global UNIT_T*)(image + d);                                                 \
            __global const UNIT_T* in = (__global const UNIT_T*)(image + s);                                      \
            for (uint u = 0; u < units; ++u) out[u] = in[u];                                                      \
        }                                                                                                          \
    }

ISEAM_COPY_KERNEL(stitch_copy_1, uchar)
ISEAM_COPY_KERNEL(stitch_copy_2, ushort)
ISEAM_COPY_KERNEL(stitch_copy_4, uint)

/* Weighted rows, the arithmetic of lib/run/reference.cpp. A row of one
 * term with weight 1.0f is a bit copy there, so here too. The channels are
 * summed as float4 lanes: each lane's product and sum is the same correctly
 * rounded float operation as the reference's scalar one. With sRGB, channels
 * 0-2 are colour; channel 3 exists only in RGBA and is alpha (linear). One
 * pass: a bad source index abandons the row before anything is written. */
ISEAM_INLINE float4 iseam_decode4(__global const uchar* p, uint channels, int format, int srgb,
                                  __global const float* lut) {
    float4 v = (float4)(0.0f);
    v.x = iseam_decode(p, 0u, format, srgb, lut);
    if (channels > 1u) v.y = iseam_decode(p, 1u, format, srgb, lut);
    if (channels > 2u) v.z = iseam_decode(p, 2u, format, srgb, lut);
    if (channels > 3u) v.w = iseam_decode(p, 3u, format, 0, lut);
    return v;
}

ISEAM_INLINE void iseam_weighted_row(__global uchar* image, ulong limit, uint width, ulong texels, ulong pitch,
                                     uint pixel, uint channels, int srgb, __global const uint* map,
                                     uint dst_base, uint off_base, uint src_base, uint weight_base, uint r, uint terms,
                                     __global const float* lut, const int format) {
    uint k0 = map[off_base + r], k1 = map[off_base + r + 1u];
    if (k0 >= k1 || k1 > terms) return;
    long d = iseam_texel_offset(map[dst_base + r], width, texels, pitch, pixel, limit);
    if (d < 0) return;
    __global uchar* out = image + d;
    long s = iseam_texel_offset(map[src_base + k0], width, texels, pitch, pixel, limit);
    if (s < 0) return;
    float w = as_float(map[weight_base + k0]);
    if (k1 - k0 == 1u && w == 1.0f) {
        __global const uchar* in = image + s;
        for (uint b = 0; b < pixel; ++b) out[b] = in[b];
        return;
    }
    float4 acc = w * iseam_decode4(image + s, channels, format, srgb, lut);
    for (uint k = k0 + 1u; k < k1; ++k) {
        s = iseam_texel_offset(map[src_base + k], width, texels, pitch, pixel, limit);
        if (s < 0) return;
        w = as_float(map[weight_base + k]);
        float4 term = w * iseam_decode4(image + s, channels, format, srgb, lut);
        acc = acc + term;
    }
    iseam_encode(out, 0u, acc.x, format, srgb, lut);
    if (channels > 1u) iseam_encode(out, 1u, acc.y, format, srgb, lut);
    if (channels > 2u) iseam_encode(out, 2u, acc.z, format, srgb, lut);
    if (channels > 3u) iseam_encode(out, 3u, acc.w, format, 0, lut);
}

/* A weighted row is long enough that a CPU core has only a few rows' loads
 * in flight, and the sources are scattered: without a hint each row waits
 * for its cache misses. So a work-item doing many rows asks for the sources
 * of the row ISEAM_AHEAD places ahead (its first 8 terms; a hint: it reads
 * nothing). */
ISEAM_INLINE void iseam_prefetch_row(__global const uchar* image, ulong limit, uint width, ulong texels, ulong pitch,
                                     uint pixel, __global const uint* map, uint off_base, uint src_base, uint r,
                                     uint terms) {
    uint k0 = map[off_base + r], k1 = min(min(map[off_base + r + 1u], terms), k0 + 8u);
    for (uint k = k0; k < k1; ++k) {
        long s = iseam_texel_offset(map[src_base + k], width, texels, pitch, pixel, limit);
        if (s >= 0) ISEAM_PREFETCH(image + s, (size_t)pixel);
    }
}

#define ISEAM_WEIGHTED_KERNEL(NAME, FORMAT)                                                                       \
    __kernel void NAME(__global uchar* image, ulong base, ulong limit, uint width, ulong texels, ulong pitch,     \
                       uint pixel, uint channels, int srgb, __global const uint* map,                            \
                       uint dst_base, uint off_base, uint src_base, uint weight_base, uint rows, uint terms,     \
                       __global const float* lut, uint per_item, ISEAM_PICK_PARAMS) {                            \
        image += base;                                                                                            \
        uint first = (uint)get_global_id(0) * per_item, items = iseam_items(pick, picked, rows);                  \
        uint end = min(first + per_item, items), reach = iseam_reach(per_item, end, items);                       \
        for (uint i = first; i < end; ++i) {                                                                      \
            uint r = iseam_row(pick, pick_base, i);                                                               \
            if (r >= rows) continue;                                                                              \
            if (i + ISEAM_AHEAD < reach) {                                                                        \
                uint ahead = iseam_row(pick, pick_base, i + ISEAM_AHEAD);                                         \
                if (ahead < rows)                                                                                 \
                    iseam_prefetch_row(image, limit, width, texels, pitch, pixel, map, off_base, src_base,       \
                                       ahead, terms);                                                             \
            }                                                                                                     \
            iseam_weighted_row(image, limit, width, texels, pitch, pixel, channels, srgb, map, dst_base,         \
                               off_base, src_base, weight_base, r, terms, lut, FORMAT);                           \
        }                                                                                                         \
    }

ISEAM_WEIGHTED_KERNEL(stitch_weighted_u8, ISEAM_UINT8)
ISEAM_WEIGHTED_KERNEL(stitch_weighted_u16, ISEAM_UINT16)
ISEAM_WEIGHTED_KERNEL(stitch_weighted_f16, ISEAM_HALF)
ISEAM_WEIGHTED_KERNEL(stitch_weighted_f32, ISEAM_FLOAT32)

/* RGBA8 on tightly packed, 4-byte aligned rows (the common texture): each
 * term one 4-byte load of a uchar4, decoded through the same table, summed
 * in the same order and encoded by the same rules as iseam_weighted_row, so
 * the bits are those of every other path. `texels` bounds every index.
 * Terms go in blocks of four where the row has four left (one vector load of
 * their sources and of their weights, one range check): a weighted row's
 * cost is its instructions, and the per-term loop was half of them. */
ISEAM_INLINE float4 iseam_decode_rgba8(uchar4 p, __global const float* colour, __global const float* alpha) {
    return (float4)(colour[p.x], colour[p.y], colour[p.z], alpha[p.w]);
}

/* acc plus four terms, in order; `start`: they are the row's first, so the
 * first product is the sum (as in every other path), not added to acc. */
ISEAM_INLINE float4 iseam_rgba8_terms4(__global const uchar4* image, uint4 s, float4 w, float4 acc, int start,
                                       __global const float* colour, __global const float* alpha) {
    float4 t = w.x * iseam_decode_rgba8(image[s.x], colour, alpha);
    acc = start ? t : acc + t;
    acc = acc + w.y * iseam_decode_rgba8(image[s.y], colour, alpha);
    acc = acc + w.z * iseam_decode_rgba8(image[s.z], colour, alpha);
    return acc + w.w * iseam_decode_rgba8(image[s.w], colour, alpha);
}
ISEAM_INLINE uint iseam_max4(uint4 v) { return max(max(v.x, v.y), max(v.z, v.w)); }

__kernel void stitch_weighted_rgba8_tight(__global uchar4* image, ulong base_units, ulong texels, int srgb,
                                          __global const uint* map, uint dst_base, uint off_base, uint src_base,
                                          uint weight_base, uint rows, uint terms, __global const float* lut,
                                          uint per_item, ISEAM_PICK_PARAMS) {
    image += base_units;
    __global const float* colour = lut + (srgb ? LUT_SRGB_DECODE : LUT_UNORM8);
    __global const float* alpha = lut + LUT_UNORM8;
    const float encode_lo = lut[LUT_SRGB_ENCODE + 1u], encode_hi = lut[LUT_SRGB_ENCODE + 255u];
    uint first = (uint)get_global_id(0) * per_item, items = iseam_items(pick, picked, rows);
    uint end = min(first + per_item, items), reach = iseam_reach(per_item, end, items);
    for (uint i = first; i < end; ++i) {
        uint r = iseam_row(pick, pick_base, i);
        if (r >= rows) continue;
        uint ahead = i + ISEAM_AHEAD < reach ? iseam_row(pick, pick_base, i + ISEAM_AHEAD) : rows;
        if (ahead < rows) {
            uint a0 = map[off_base + ahead], a1 = min(min(map[off_base + ahead + 1u], terms), a0 + 8u);
            for (uint k = a0; k < a1; ++k) {
                uint s = map[src_base + k];
                if ((ulong)s < texels) ISEAM_PREFETCH(image + s, (size_t)4);
            }
        }
        uint k0 = map[off_base + r], k1 = map[off_base + r + 1u];
        if (k0 >= k1 || k1 > terms) continue;
        uint d = map[dst_base + r];
        if ((ulong)d >= texels) continue;
        float4 acc = (float4)(0.0f);
        uint k = k0;
        if (k1 - k0 >= 4u) {
            uint4 s4 = vload4(0, map + src_base + k);
            if ((ulong)iseam_max4(s4) >= texels) continue;
            acc = iseam_rgba8_terms4(image, s4, as_float4(vload4(0, map + weight_base + k)), acc, 1, colour, alpha);
            k += 4u;
        } else {
            uint s = map[src_base + k];
            if ((ulong)s >= texels) continue;
            float w = as_float(map[weight_base + k]);
            if (k1 - k0 == 1u && w == 1.0f) {
                image[d] = image[s];
                continue;
            }
            acc = w * iseam_decode_rgba8(image[s], colour, alpha);
            k += 1u;
        }
        bool bad = false;
        for (; k + 4u <= k1; k += 4u) {
            uint4 s4 = vload4(0, map + src_base + k);
            if ((ulong)iseam_max4(s4) >= texels) {
                bad = true;
                break;
            }
            acc = iseam_rgba8_terms4(image, s4, as_float4(vload4(0, map + weight_base + k)), acc, 0, colour, alpha);
        }
        for (; !bad && k < k1; ++k) {
            uint s = map[src_base + k];
            if ((ulong)s >= texels) {
                bad = true;
                break;
            }
            float4 term = as_float(map[weight_base + k]) * iseam_decode_rgba8(image[s], colour, alpha);
            acc = acc + term;
        }
        if (bad) continue;
        uchar4 out = convert_uchar4(iseam_clamp_scaled4(acc, 255.0f));
        if (srgb) out.xyz = convert_uchar3(iseam_srgb_encode3(lut, acc.xyz, encode_lo, encode_hi));
        image[d] = out;
    }
}
