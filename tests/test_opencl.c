/* The OpenCL runtime (DESIGN §6) against the reference path: bit-identical
 * results for every kind of map, format, channel count, the sRGB option and
 * row pitch padding; application-owned context, queue and buffer; program
 * caching; the build log on failure; kernels that stay inside the image with
 * maps nobody validated; and (run as `test_opencl --no-device` with the ICD
 * loader pointed at an empty directory) the no-device path.
 *
 * Without any OpenCL platform the normal run exits with 77, which ctest
 * reports as skipped (SKIP_RETURN_CODE). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include "iseam/iseam.h"
#include "api/testing.h"
#include "crafted.h"

/* ------------------------------------------------------------ helpers */

static iseam_runtime* g_runtime = NULL; /* default device, shared by the tests */

static const iseam_format kFormats[4] = {ISEAM_FORMAT_UINT8, ISEAM_FORMAT_UINT16, ISEAM_FORMAT_HALF,
                                         ISEAM_FORMAT_FLOAT32};

static void expect_ok(iseam_status s, const char* what) {
    if (s != ISEAM_STATUS_OK) print_error("%s: %s (%s)\n", what, iseam_status_name(s), iseam_last_error());
    assert_int_equal(s, ISEAM_STATUS_OK);
}

/* Stitches a copy of `img` with the reference path and another with the
 * runtime; both must be bit-identical (padding included), and differ from
 * the input (so the comparison means something). */
static void compare_paths(iseam_runtime* rt, const iseam_stitch_map* map, const iseam_device_map* dmap,
                          uint32_t level, const host_image* img, int srgb) {
    iseam_stitch_options o;
    iseam_stitch_options_init(&o);
    o.srgb = srgb;
    uint8_t* ref = malloc(img->size);
    uint8_t* dev = malloc(img->size);
    memcpy(ref, img->bytes, img->size);
    memcpy(dev, img->bytes, img->size);
    iseam_image ri = img->image, di = img->image;
    ri.data = ref;
    di.data = dev;
    expect_ok(iseam_stitch_map_apply(map, level, &ri, &o), "iseam_stitch_map_apply");
    expect_ok(iseam_runtime_apply(rt, dmap, level, &di, &o), "iseam_runtime_apply");
    if (memcmp(ref, dev, img->size) != 0) {
        for (size_t i = 0; i < img->size; ++i)
            if (ref[i] != dev[i]) {
                print_error("level %u format %d channels %u srgb %d pitch %zu: first difference at byte %zu: "
                            "reference %02x, OpenCL %02x\n",
                            level, (int)img->image.format, img->image.channels, srgb, img->image.row_pitch, i, ref[i],
                            dev[i]);
                break;
            }
        fail();
    }
    assert_true(memcmp(ref, img->bytes, img->size) != 0);
    free(ref);
    free(dev);
}

/* Every format, channel count and sRGB setting, with and without padding. */
static void compare_all_formats(const crafted_map* cm, int finite) {
    iseam_device_map* dmap = NULL;
    expect_ok(iseam_runtime_upload(g_runtime, cm->map, &dmap), "iseam_runtime_upload");
    for (uint32_t l = 0; l < cm->levels; ++l) {
        const uint32_t w = cm->width >> l ? cm->width >> l : 1, h = cm->height >> l ? cm->height >> l : 1;
        for (int f = 0; f < 4; ++f)
            for (uint32_t c = 1; c <= 4; ++c)
                for (int srgb = 0; srgb <= 1; ++srgb)
                    for (size_t pad = 0; pad <= 5; pad += 5) {
                        host_image img = host_image_new(w, h, c, kFormats[f], pad, finite);
                        compare_paths(g_runtime, cm->map, dmap, l, &img, srgb);
                        free(img.bytes);
                    }
    }
    iseam_device_map_destroy(dmap);
}

/* ------------------------------------------------- bit-identical results */

static void copies_match_reference(void** state) {
    (void)state;
    crafted_map cm = craft_map(37, 23, 1, 1, 0, 0.15);
    compare_all_formats(&cm, 0); /* random bits: NaN payloads must move unchanged */
    iseam_stitch_map_destroy(cm.map);
}

static void weighted_rows_match_reference(void** state) {
    (void)state;
    crafted_map cm = craft_map(31, 29, 1, 1, 1, 0.2);
    compare_all_formats(&cm, 1);
    iseam_stitch_map_destroy(cm.map);
}

static void several_waves_match_reference(void** state) {
    (void)state;
    crafted_map cm = craft_map(40, 24, 1, 5, 2, 0.3);
    compare_all_formats(&cm, 1);
    iseam_stitch_map_destroy(cm.map);
}

static void several_levels_match_reference(void** state) {
    (void)state;
    crafted_map cm = craft_map(64, 32, 3, 3, 2, 0.2);
    compare_all_formats(&cm, 1);
    iseam_stitch_map_destroy(cm.map);
}

/* NaN and infinity inputs in weighted rows: NaN results are canonical, so
 * even these agree bit for bit. */
static void weighted_rows_with_nan_inputs_match_reference(void** state) {
    (void)state;
    crafted_map cm = craft_map(31, 29, 1, 2, 2, 0.2);
    compare_all_formats(&cm, 0);
    iseam_stitch_map_destroy(cm.map);
}

/* A larger image, so work-groups are full and the tail group is partial,
 * with the CPU work split, the GPU one (one row per work-item) and an odd
 * one. */
static void large_map_matches_reference_every_work_split(void** state) {
    (void)state;
    crafted_map cm = craft_map(300, 200, 1, 3, 2, 0.1);
    iseam_device_map* dmap = NULL;
    expect_ok(iseam_runtime_upload(g_runtime, cm.map, &dmap), "iseam_runtime_upload");
    const uint32_t per_item[3] = {32, 1, 7};
    const size_t local[3] = {64, 256, 3};
    for (int s = 0; s < 3; ++s) {
        expect_ok(iseam_testing_set_launch_shape(g_runtime, per_item[s], local[s]), "iseam_testing_set_launch_shape");
        for (int f = 0; f < 4; ++f) {
            host_image img = host_image_new(300, 200, 4, kFormats[f], 0, 1);
            compare_paths(g_runtime, cm.map, dmap, 0, &img, 0);
            compare_paths(g_runtime, cm.map, dmap, 0, &img, 1);
            free(img.bytes);
        }
    }
    assert_int_equal(iseam_testing_set_launch_shape(g_runtime, 0, 64), ISEAM_STATUS_INVALID_ARGUMENT);
    /* back to the default split of this device */
    iseam_runtime_info info;
    info.struct_size = sizeof info;
    expect_ok(iseam_runtime_get_info(g_runtime, &info), "iseam_runtime_get_info");
    const int gpu = info.device.type == ISEAM_DEVICE_GPU;
    expect_ok(iseam_testing_set_launch_shape(g_runtime, gpu ? 1 : 32, gpu ? 256 : 64), "iseam_testing_set_launch_shape");
    iseam_device_map_destroy(dmap);
    iseam_stitch_map_destroy(cm.map);
}

/* Stitch maps from the real pipeline on a subdivided cube (a pure quad mesh,
 * so a GPP with 8 valence-3 singularities), every filter: OpenCL equals the
 * reference and the seam metric is small on the OpenCL result. */
static void pipeline_maps_match_reference(void** state) {
    (void)state;
    enum { N = 3 };
    double positions[6 * (N + 1) * (N + 1) * 3];
    uint32_t corners[6 * N * N * 4], sizes[6 * N * N];
    size_t nv = 0, nf = 0;
    /* each face: its own grid of vertices, welded below by position */
    static const int axes[6][3] = {{0, 1, 2}, {0, 1, 2}, {1, 2, 0}, {1, 2, 0}, {2, 0, 1}, {2, 0, 1}};
    uint32_t face_vertex[6][N + 1][N + 1];
    for (int face = 0; face < 6; ++face) {
        const double side = face % 2 ? 1.0 : -1.0;
        for (int i = 0; i <= N; ++i)
            for (int j = 0; j <= N; ++j) {
                double p[3];
                p[axes[face][0]] = -1.0 + 2.0 * i / N;
                p[axes[face][1]] = -1.0 + 2.0 * j / N;
                p[axes[face][2]] = side;
                size_t found = nv;
                for (size_t v = 0; v < nv; ++v)
                    if (fabs(positions[3 * v] - p[0]) + fabs(positions[3 * v + 1] - p[1]) +
                            fabs(positions[3 * v + 2] - p[2]) <
                        1e-9)
                        found = v;
                if (found == nv) {
                    memcpy(&positions[3 * nv], p, sizeof p);
                    ++nv;
                }
                face_vertex[face][i][j] = (uint32_t)found;
            }
        for (int i = 0; i < N; ++i)
            for (int j = 0; j < N; ++j) {
                uint32_t q[4] = {face_vertex[face][i][j], face_vertex[face][i + 1][j], face_vertex[face][i + 1][j + 1],
                                 face_vertex[face][i][j + 1]};
                if (side < 0) { /* counter-clockwise seen from outside */
                    const uint32_t t = q[1];
                    q[1] = q[3];
                    q[3] = t;
                }
                memcpy(&corners[4 * nf], q, sizeof q);
                sizes[nf++] = 4;
            }
    }
    iseam_mesh_desc desc;
    iseam_mesh_desc_init(&desc);
    desc.positions = positions;
    desc.vertex_count = nv;
    desc.facet_sizes = sizes;
    desc.corners = corners;
    desc.facet_count = nf;
    for (int filter = 0; filter < 4; ++filter) {
        iseam_build_options bo;
        iseam_build_options_init(&bo);
        bo.filter = (iseam_filter)filter;
        bo.scale = 4;
        iseam_atlas* atlas = NULL;
        expect_ok(iseam_atlas_build(&desc, &bo, &atlas), "iseam_atlas_build");
        const iseam_stitch_map* map = iseam_atlas_stitch_map(atlas);
        iseam_stitch_map_info info;
        info.struct_size = sizeof info;
        expect_ok(iseam_stitch_map_get_info(map, &info), "iseam_stitch_map_get_info");
        assert_true(info.rows > 0);
        iseam_device_map* dmap = NULL;
        expect_ok(iseam_runtime_upload(g_runtime, map, &dmap), "iseam_runtime_upload");
        for (int f = 0; f < 4; ++f)
            for (int srgb = 0; srgb <= 1; ++srgb) {
                host_image img = host_image_new(info.width, info.height, f == 0 ? 4 : 1 + (uint32_t)f, kFormats[f],
                                                0, 0);
                compare_paths(g_runtime, map, dmap, 0, &img, srgb);
                free(img.bytes);
            }
        /* the seam oracle on the OpenCL result, 8-bit RGBA */
        host_image img = host_image_new(info.width, info.height, 4, ISEAM_FORMAT_UINT8, 0, 0);
        expect_ok(iseam_runtime_apply(g_runtime, dmap, 0, &img.image, NULL), "iseam_runtime_apply");
        iseam_mesh_desc out;
        expect_ok(iseam_atlas_get_mesh(atlas, &out), "iseam_atlas_get_mesh");
        iseam_seam_error_result res;
        expect_ok(iseam_seam_error(&out, &img.image, (iseam_filter)filter, NULL, &res), "iseam_seam_error");
        assert_true(res.seam_edges > 0);
        if (!(res.max_error <= 0.25 / 255.0))
            print_error("filter %s: seam error %g after OpenCL stitching\n", iseam_filter_name((iseam_filter)filter),
                        res.max_error);
        assert_true(res.max_error <= 0.25 / 255.0);
        free(img.bytes);
        iseam_device_map_destroy(dmap);
        iseam_atlas_destroy(atlas);
    }
}

/* ------------------------------------------------------ API behaviours */

static void size_mismatch_refused_image_untouched(void** state) {
    (void)state;
    crafted_map cm = craft_map(16, 8, 2, 1, 0, 0.2);
    iseam_device_map* dmap = NULL;
    expect_ok(iseam_runtime_upload(g_runtime, cm.map, &dmap), "iseam_runtime_upload");
    host_image img = host_image_new(16, 8, 2, ISEAM_FORMAT_UINT8, 0, 0);
    uint8_t* before = malloc(img.size);
    memcpy(before, img.bytes, img.size);
    assert_int_equal(iseam_runtime_apply(g_runtime, dmap, 1, &img.image, NULL), ISEAM_STATUS_SIZE_MISMATCH);
    assert_true(strstr(iseam_last_error(), "16x8") != NULL);
    assert_int_equal(iseam_runtime_apply(g_runtime, dmap, 2, &img.image, NULL), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_memory_equal(img.bytes, before, img.size);
    free(before);
    free(img.bytes);
    iseam_device_map_destroy(dmap);
    iseam_stitch_map_destroy(cm.map);
}

static void device_list_and_selection(void** state) {
    (void)state;
    size_t count = 0;
    expect_ok(iseam_device_count(&count), "iseam_device_count");
    assert_true(count >= 1);
    iseam_device_info info;
    memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    int has_gpu = 0;
    for (size_t i = 0; i < count; ++i) {
        expect_ok(iseam_device_get_info(i, &info), "iseam_device_get_info");
        assert_int_equal(info.index, i);
        assert_true(info.name[0] != '\0');
        has_gpu |= info.type == ISEAM_DEVICE_GPU;
    }
    assert_int_equal(iseam_device_get_info(count, &info), ISEAM_STATUS_INVALID_ARGUMENT);
    info.struct_size = 3;
    assert_int_equal(iseam_device_get_info(0, &info), ISEAM_STATUS_INVALID_ARGUMENT);

    /* by name substring (case-insensitive) and by index */
    iseam_device_info first;
    first.struct_size = sizeof first;
    expect_ok(iseam_device_get_info(0, &first), "iseam_device_get_info");
    char part[8] = {0};
    for (int i = 0; i < 4 && first.name[i]; ++i)
        part[i] = (char)((first.name[i] >= 'a' && first.name[i] <= 'z') ? first.name[i] - 32 : first.name[i]);
    iseam_runtime_options o;
    iseam_runtime_options_init(&o);
    assert_int_equal(o.device_index, -1);
    o.device_type = ISEAM_DEVICE_ANY;
    o.device_name = part;
    iseam_runtime* rt = NULL;
    expect_ok(iseam_runtime_create(&o, &rt), "iseam_runtime_create by name");
    iseam_runtime_info ri;
    ri.struct_size = sizeof ri;
    expect_ok(iseam_runtime_get_info(rt, &ri), "iseam_runtime_get_info");
    assert_true(strstr(ri.device.name, first.name) != NULL || strstr(first.name, part) != NULL ||
                ri.device.type == first.type);
    assert_int_equal(ri.owns_context, 1);
    iseam_runtime_destroy(rt);

    iseam_runtime_options_init(&o);
    o.device_index = (int32_t)count;
    rt = (iseam_runtime*)0x1;
    assert_int_equal(iseam_runtime_create(&o, &rt), ISEAM_STATUS_NO_DEVICE);
    assert_ptr_equal(rt, (iseam_runtime*)0x1);
    assert_true(strstr(iseam_last_error(), "index") != NULL);

    iseam_runtime_options_init(&o);
    o.device_name = "no-such-device-name-xyz";
    assert_int_equal(iseam_runtime_create(&o, &rt), ISEAM_STATUS_NO_DEVICE);
    assert_true(strstr(iseam_last_error(), "no-such-device-name-xyz") != NULL);

    if (!has_gpu) {
        iseam_runtime_options_init(&o);
        o.device_type = ISEAM_DEVICE_GPU;
        assert_int_equal(iseam_runtime_create(&o, &rt), ISEAM_STATUS_NO_DEVICE);
    }
    iseam_runtime_options_init(&o);
    o.struct_size = 1;
    assert_int_equal(iseam_runtime_create(&o, &rt), ISEAM_STATUS_INVALID_ARGUMENT);
    iseam_runtime_destroy(NULL);
    iseam_device_map_destroy(NULL);
}

static void failed_build_returns_its_log(void** state) {
    (void)state;
    const iseam_status s =
        iseam_testing_build_program(g_runtime, "__kernel void broken(__global int* p) { p[0] = undeclared_name; }");
    assert_int_equal(s, ISEAM_STATUS_DEVICE_ERROR);
    assert_true(strstr(iseam_last_error(), "build log") != NULL);
    assert_true(strstr(iseam_last_error(), "undeclared_name") != NULL);
}

/* Application context, queue and buffer; programs cached per context. */
static void application_context_queue_and_buffer(void** state) {
    (void)state;
    iseam_runtime_info gi;
    gi.struct_size = sizeof gi;
    expect_ok(iseam_runtime_get_info(g_runtime, &gi), "iseam_runtime_get_info");
    cl_device_id device = NULL;
    assert_int_equal(clGetCommandQueueInfo((cl_command_queue)gi.command_queue, CL_QUEUE_DEVICE, sizeof device, &device,
                                           NULL),
                     CL_SUCCESS);
    cl_int e = CL_SUCCESS;
    cl_context ctx = clCreateContext(NULL, 1, &device, NULL, NULL, &e);
    assert_int_equal(e, CL_SUCCESS);
    cl_command_queue queue = clCreateCommandQueue(ctx, device, 0, &e);
    assert_int_equal(e, CL_SUCCESS);

    const uint64_t builds_before = gi.program_builds;
    iseam_runtime* a = NULL;
    iseam_runtime* b = NULL;
    expect_ok(iseam_runtime_create_from_cl(ctx, queue, &a), "iseam_runtime_create_from_cl");
    iseam_runtime_info ia;
    ia.struct_size = sizeof ia;
    expect_ok(iseam_runtime_get_info(a, &ia), "iseam_runtime_get_info");
    assert_int_equal(ia.owns_context, 0);
    assert_int_equal(ia.program_reused, 0);
    assert_true(ia.program_builds == builds_before + 1);
    assert_ptr_equal(ia.context, ctx);
    assert_ptr_equal(ia.command_queue, queue);

    /* a second runtime on the same context does not rebuild */
    expect_ok(iseam_runtime_create_from_cl(ctx, queue, &b), "iseam_runtime_create_from_cl (second)");
    iseam_runtime_info ib;
    ib.struct_size = sizeof ib;
    expect_ok(iseam_runtime_get_info(b, &ib), "iseam_runtime_get_info");
    assert_int_equal(ib.program_reused, 1);
    assert_true(ib.program_builds == ia.program_builds);

    /* the map uploaded through one runtime serves the other */
    crafted_map cm = craft_map(33, 17, 1, 3, 2, 0.25);
    iseam_device_map* dmap = NULL;
    expect_ok(iseam_runtime_upload(a, cm.map, &dmap), "iseam_runtime_upload");
    iseam_runtime_destroy(a);

    /* an image at byte offset 48 in an application buffer, with padding */
    const uint32_t w = 33, h = 17, c = 4;
    const size_t pitch = w * c * 2 + 6, offset = 48, span = (h - 1) * pitch + w * c * 2, total = offset + span + 40;
    uint8_t* host = malloc(total);
    fill_random(host, total, ISEAM_FORMAT_HALF, 0, 1, 1); /* guards: any bytes */
    fill_random(host + offset, span, ISEAM_FORMAT_HALF, 1, pitch, w * c * 2);
    cl_mem buffer = clCreateBuffer(ctx, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, total, host, &e);
    assert_int_equal(e, CL_SUCCESS);
    iseam_cl_image ci = {buffer, offset, w, h, c, ISEAM_FORMAT_HALF, pitch};
    iseam_stitch_options so;
    iseam_stitch_options_init(&so);
    expect_ok(iseam_runtime_apply_cl_buffer(b, dmap, 0, &ci, &so), "iseam_runtime_apply_cl_buffer");
    uint8_t* back = malloc(total);
    /* same in-order queue: the read sees the stitched texels */
    assert_int_equal(clEnqueueReadBuffer(queue, buffer, CL_TRUE, 0, total, back, 0, NULL, NULL), CL_SUCCESS);
    iseam_image ri = {host + offset, w, h, c, ISEAM_FORMAT_HALF, pitch};
    uint8_t* expected = malloc(total);
    memcpy(expected, host, total);
    ri.data = expected + offset;
    expect_ok(iseam_stitch_map_apply(cm.map, 0, &ri, NULL), "iseam_stitch_map_apply");
    assert_memory_equal(back, expected, total);
    assert_true(memcmp(back, host, total) != 0);

    /* refused: a buffer too small for the image, a read-only buffer */
    ci.offset = offset + 41;
    assert_int_equal(iseam_runtime_apply_cl_buffer(b, dmap, 0, &ci, NULL), ISEAM_STATUS_INVALID_ARGUMENT);
    ci.offset = offset;
    cl_mem ro = clCreateBuffer(ctx, CL_MEM_READ_ONLY, total, NULL, &e);
    assert_int_equal(e, CL_SUCCESS);
    ci.buffer = ro;
    assert_int_equal(iseam_runtime_apply_cl_buffer(b, dmap, 0, &ci, NULL), ISEAM_STATUS_INVALID_ARGUMENT);
    /* a map of another context */
    iseam_device_map* other = NULL;
    expect_ok(iseam_runtime_upload(g_runtime, cm.map, &other), "iseam_runtime_upload");
    ci.buffer = buffer;
    assert_int_equal(iseam_runtime_apply_cl_buffer(b, other, 0, &ci, NULL), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_int_equal(iseam_runtime_apply_cl_buffer(g_runtime, dmap, 0, &ci, NULL), ISEAM_STATUS_INVALID_ARGUMENT);
    expect_ok(iseam_runtime_finish(b), "iseam_runtime_finish");
    iseam_device_map_destroy(other);

    /* the application may release its handles: the runtime retains them */
    iseam_device_map_destroy(dmap);
    iseam_runtime_destroy(b);
    clReleaseMemObject(ro);
    clReleaseMemObject(buffer);
    clReleaseCommandQueue(queue);
    clReleaseContext(ctx);
    free(host);
    free(back);
    free(expected);
    iseam_stitch_map_destroy(cm.map);
}

static void out_of_order_queue_refused(void** state) {
    (void)state;
    iseam_runtime_info gi;
    gi.struct_size = sizeof gi;
    expect_ok(iseam_runtime_get_info(g_runtime, &gi), "iseam_runtime_get_info");
    cl_device_id device = NULL;
    clGetCommandQueueInfo((cl_command_queue)gi.command_queue, CL_QUEUE_DEVICE, sizeof device, &device, NULL);
    cl_command_queue_properties supported = 0;
    clGetDeviceInfo(device, CL_DEVICE_QUEUE_PROPERTIES, sizeof supported, &supported, NULL);
    if (!(supported & CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE)) skip();
    cl_command_queue q =
        clCreateCommandQueue((cl_context)gi.context, device, CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE, NULL);
    assert_non_null(q);
    iseam_runtime* rt = NULL;
    assert_int_equal(iseam_runtime_create_from_cl(gi.context, q, &rt), ISEAM_STATUS_INVALID_ARGUMENT);
    assert_true(strstr(iseam_last_error(), "out-of-order") != NULL);
    clReleaseCommandQueue(q);
}

/* Out-of-range indices handed straight to the kernels: valid rows are
 * applied, every other row is skipped, and no byte outside the image changes
 * (guard bytes around it, in host memory and in a cl_mem buffer), with padded
 * rows and with tightly packed ones (their own copy kernels). */
static void unvalidated_map_stays_inside_the_image(void** state) {
    (void)state;
    const uint32_t w = 8, h = 6, n = w * h;
    /* wave 0: copies, some out of range */
    const uint32_t c_dst[6] = {3, n, 0xffffffffu, 5, n + w, 7};
    const uint32_t c_off[7] = {0, 1, 2, 3, 4, 5, 6};
    const uint32_t c_src[6] = {1, 2, 3, n, 0x80000000u, 0};
    const float c_w[6] = {1, 1, 1, 1, 1, 1};
    /* wave 1: weighted rows with bad indices and broken offsets; rows 6-15
     * are broken too, so that a CPU work-item's prefetch of the row 8 ahead
     * (cl/stitch.cl) meets bad offsets and indices as well */
    const uint32_t g_dst[16] = {10, n, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24};
    const uint32_t g_off[17] = {0, 2, 4, 6, 5, 1000, 0xffffffffu, 0, 0xfffffff0u, 3, 3, 7, 1, 5, 5, 0xffffffffu, 2};
    const uint32_t g_src[6] = {1, 2, 1, 2, n + 3, 2};
    const float g_w[6] = {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f};
    const iseam_wave_view waves[2] = {{6, 6, c_dst, c_off, c_src, c_w}, {16, 6, g_dst, g_off, g_src, g_w}};
    iseam_device_map* dmap = NULL;
    expect_ok(iseam_testing_upload_unvalidated(g_runtime, w, h, 2, waves, &dmap), "iseam_testing_upload_unvalidated");
    enum { GUARD = 4096 };
    for (int run = 0; run < 8; ++run) {
        const int f = run % 4, padded = run < 4;
        const uint32_t c = 3;
        const size_t pixel = c * iseam_format_size(kFormats[f]), pitch = w * pixel + (padded ? 3 : 0);
        const size_t span = (h - 1) * pitch + w * pixel;
        const size_t total = GUARD + span + GUARD;
        uint8_t* mem = malloc(total);
        fill_random(mem, total, kFormats[f], 0, 1, 1);
        fill_random(mem + GUARD, span, kFormats[f], 1, pitch, w * pixel);
        uint8_t* before = malloc(total);
        memcpy(before, mem, total);
        iseam_image img = {mem + GUARD, w, h, c, kFormats[f], pitch};
        expect_ok(iseam_runtime_apply(g_runtime, dmap, 0, &img, NULL), "iseam_runtime_apply");
        assert_memory_equal(mem, before, GUARD);
        assert_memory_equal(mem + GUARD + span, before + GUARD + span, GUARD);
        uint8_t* px = mem + GUARD;
#define AT(p, i) ((p) + ((i) / w) * pitch + ((i) % w) * pixel)
        /* the valid copies ran: 3 <- 1, 7 <- 0 */
        assert_memory_equal(AT(px, 3), AT(before + GUARD, 1), pixel);
        assert_memory_equal(AT(px, 7), AT(before + GUARD, 0), pixel);
        /* rows 5 (bad src), 11's neighbours with broken offsets: untouched */
        assert_memory_equal(AT(px, 5), AT(before + GUARD, 5), pixel);
        assert_memory_equal(AT(px, 12), AT(before + GUARD, 12), pixel);
        assert_memory_equal(AT(px, 13), AT(before + GUARD, 13), pixel);
        assert_memory_equal(AT(px, 14), AT(before + GUARD, 14), pixel);
        for (uint32_t i = 15; i <= 24; ++i) assert_memory_equal(AT(px, i), AT(before + GUARD, i), pixel);

        /* the same through a cl_mem buffer with guards */
        iseam_runtime_info gi;
        gi.struct_size = sizeof gi;
        expect_ok(iseam_runtime_get_info(g_runtime, &gi), "iseam_runtime_get_info");
        cl_int e = CL_SUCCESS;
        cl_mem buf = clCreateBuffer((cl_context)gi.context, CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, total, before, &e);
        assert_int_equal(e, CL_SUCCESS);
        iseam_cl_image ci = {buf, GUARD, w, h, c, kFormats[f], pitch};
        expect_ok(iseam_runtime_apply_cl_buffer(g_runtime, dmap, 0, &ci, NULL), "iseam_runtime_apply_cl_buffer");
        uint8_t* back = malloc(total);
        assert_int_equal(clEnqueueReadBuffer((cl_command_queue)gi.command_queue, buf, CL_TRUE, 0, total, back, 0, NULL,
                                             NULL),
                         CL_SUCCESS);
        assert_memory_equal(back, before, GUARD);
        assert_memory_equal(back + GUARD + span, before + GUARD + span, GUARD);
        assert_memory_equal(back, mem, total); /* same result as the host path */
#undef AT
        clReleaseMemObject(buf);
        free(back);
        free(before);
        free(mem);
    }
    iseam_device_map_destroy(dmap);
}

/* The packed RGBA8 kernel checks a row's terms four at a time: a bad
 * source anywhere in a row (in a block of four, in the tail after one, in a
 * second block) skips the whole row, and rows of every length around the
 * blocks are applied as the reference applies them. The expected image is
 * the reference's, stitching a valid map of only the good rows. */
static void unvalidated_rgba8_rows_skip_a_bad_term_anywhere(void** state) {
    (void)state;
    enum { W = 8, H = 6, N = W * H, ROWS = 9 };
    /* term counts, and the position of a bad source (-1: none) */
    const uint32_t count[ROWS] = {4, 4, 6, 9, 5, 8, 3, 1, 12};
    const int bad_at[ROWS] = {-1, 2, 5, 6, -1, -1, -1, -1, -1};
    uint32_t dst[ROWS], off[ROWS + 1], src[64], good_dst[ROWS], good_off[ROWS + 1], good_src[64];
    float weights[64], good_weights[64];
    uint32_t rows = 0, terms = 0, good_rows = 0, good_terms = 0;
    off[0] = good_off[0] = 0;
    for (uint32_t r = 0; r < ROWS; ++r) {
        dst[r] = 30 + r;
        for (uint32_t k = 0; k < count[r]; ++k) {
            src[terms] = (int)k == bad_at[r] ? N + 2 * r : (r * 5 + k * 3) % 30;
            weights[terms] = count[r] == 1 ? 1.0f : 1.0f / (float)count[r];
            ++terms;
        }
        off[++rows] = terms;
        if (bad_at[r] >= 0) continue;
        good_dst[good_rows] = dst[r];
        memcpy(good_src + good_terms, src + off[r], count[r] * sizeof *src);
        memcpy(good_weights + good_terms, weights + off[r], count[r] * sizeof *weights);
        good_terms += count[r];
        good_off[++good_rows] = good_terms;
    }
    const iseam_wave_view all = {rows, terms, dst, off, src, weights};
    const iseam_wave_view good = {good_rows, good_terms, good_dst, good_off, good_src, good_weights};
    iseam_device_map* dmap = NULL;
    expect_ok(iseam_testing_upload_unvalidated(g_runtime, W, H, 1, &all, &dmap), "iseam_testing_upload_unvalidated");
    iseam_stitch_map* map = NULL;
    const uint32_t one_wave = 1;
    expect_ok(iseam_stitch_map_create(ISEAM_FILTER_BILINEAR, W, H, 1, &one_wave, &good, &map),
              "iseam_stitch_map_create");
    for (int srgb = 0; srgb <= 1; ++srgb) {
        iseam_stitch_options o;
        iseam_stitch_options_init(&o);
        o.srgb = srgb;
        host_image want = host_image_new(W, H, 4, ISEAM_FORMAT_UINT8, 0, 1);
        uint8_t* before = malloc(want.size);
        memcpy(before, want.bytes, want.size);
        host_image got = want;
        got.bytes = malloc(want.size);
        memcpy(got.bytes, want.bytes, want.size);
        got.image.data = got.bytes;
        expect_ok(iseam_stitch_map_apply(map, 0, &want.image, &o), "iseam_stitch_map_apply");
        expect_ok(iseam_runtime_apply(g_runtime, dmap, 0, &got.image, &o), "iseam_runtime_apply");
        assert_true(memcmp(want.bytes, before, want.size) != 0); /* the good rows changed something */
        assert_memory_equal(got.bytes, want.bytes, want.size);
        free(before);
        free(want.bytes);
        free(got.bytes);
    }
    iseam_stitch_map_destroy(map);
    iseam_device_map_destroy(dmap);
}

/* ------------------------------------------------------------ no device */

static void no_device_gives_clear_status(void** state) {
    (void)state;
    size_t count = 99;
    expect_ok(iseam_device_count(&count), "iseam_device_count");
    assert_int_equal(count, 0);
    iseam_runtime* rt = (iseam_runtime*)0x1;
    assert_int_equal(iseam_runtime_create(NULL, &rt), ISEAM_STATUS_NO_DEVICE);
    assert_ptr_equal(rt, (iseam_runtime*)0x1);
    assert_true(strstr(iseam_last_error(), "no OpenCL") != NULL);
    if (getenv("ISEAM_OPENCL_LIBRARY")) /* opencl_no_loader: the loader itself is missing */
        assert_true(strstr(iseam_last_error(), "no OpenCL loader found: ") != NULL);
    iseam_runtime_options o;
    iseam_runtime_options_init(&o);
    o.device_type = ISEAM_DEVICE_CPU;
    assert_int_equal(iseam_runtime_create(&o, &rt), ISEAM_STATUS_NO_DEVICE);
    iseam_device_info info;
    info.struct_size = sizeof info;
    assert_int_equal(iseam_device_get_info(0, &info), ISEAM_STATUS_INVALID_ARGUMENT);
    /* the reference path still works */
    crafted_map cm = craft_map(8, 8, 1, 1, 0, 0.2);
    host_image img = host_image_new(8, 8, 1, ISEAM_FORMAT_UINT8, 0, 0);
    expect_ok(iseam_stitch_map_apply(cm.map, 0, &img.image, NULL), "iseam_stitch_map_apply");
    free(img.bytes);
    iseam_stitch_map_destroy(cm.map);
}

static int setup_runtime(void** state) {
    (void)state;
    if (iseam_runtime_create(NULL, &g_runtime) != ISEAM_STATUS_OK) {
        print_error("iseam_runtime_create: %s\n", iseam_last_error());
        return -1;
    }
    return 0;
}

static int teardown_runtime(void** state) {
    (void)state;
    iseam_runtime_destroy(g_runtime);
    g_runtime = NULL;
    return 0;
}

int main(int argc, char** argv) {
    if (argc > 1 && strcmp(argv[1], "--no-device") == 0) {
        const struct CMUnitTest tests[] = {cmocka_unit_test(no_device_gives_clear_status)};
        return cmocka_run_group_tests_name("opencl_no_device", tests, NULL, NULL);
    }
    size_t count = 0;
    if (iseam_device_count(&count) != ISEAM_STATUS_OK || count == 0) {
        printf("no OpenCL platform or device: skipping the OpenCL tests\n");
        return 77;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(copies_match_reference),
        cmocka_unit_test(weighted_rows_match_reference),
        cmocka_unit_test(several_waves_match_reference),
        cmocka_unit_test(weighted_rows_with_nan_inputs_match_reference),
        cmocka_unit_test(unvalidated_rgba8_rows_skip_a_bad_term_anywhere),
        cmocka_unit_test(several_levels_match_reference),
        cmocka_unit_test(large_map_matches_reference_every_work_split),
        cmocka_unit_test(pipeline_maps_match_reference),
        cmocka_unit_test(size_mismatch_refused_image_untouched),
        cmocka_unit_test(device_list_and_selection),
        cmocka_unit_test(failed_build_returns_its_log),
        cmocka_unit_test(application_context_queue_and_buffer),
        cmocka_unit_test(out_of_order_queue_refused),
        cmocka_unit_test(unvalidated_map_stays_inside_the_image),
    };
    return cmocka_run_group_tests_name("opencl", tests, setup_runtime, teardown_runtime);
}
