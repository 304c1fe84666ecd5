/* Mesh and image files through the public API (lib/io/): the OBJ reader's
 * statements and errors (file:line), PLY / OFF / OM through OpenMesh with its
 * count check, OBJ writing, and images kept bit-exact or refused. Fixtures are
 * written into a temporary directory by each test. */
#define _XOPEN_SOURCE 700

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "iseam/iseam.h"

#include <dirent.h>
#include <ftw.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static char g_dir[256];

static const char* path(const char* name) {
    static char buf[4][512];
    static int next = 0;
    char* p = buf[next++ % 4];
    snprintf(p, sizeof buf[0], "%s/%s", g_dir, name);
    return p;
}

static void write_bytes(const char* name, const void* data, size_t size) {
    FILE* f = fopen(path(name), "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, size, f), size);
    assert_int_equal(fclose(f), 0);
}

static void write_text(const char* name, const char* text) { write_bytes(name, text, strlen(text)); }

static int file_exists(const char* name) {
    struct stat st;
    return stat(path(name), &st) == 0;
}

static int remove_entry(const char* p, const struct stat* st, int flag, struct FTW* ftw) {
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(p);
}

static int setup(void** state) {
    (void)state;
    snprintf(g_dir, sizeof g_dir, "%s/iseam-test-io.XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    return mkdtemp(g_dir) ? 0 : -1;
}

static int teardown(void** state) {
    (void)state;
    return nftw(g_dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* Number of entries in the test directory (to see that nothing was left). */
static int count_entries(void) {
    int n = 0;
    struct dirent* e;
    DIR* d = opendir(g_dir);
    assert_non_null(d);
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) ++n;
    closedir(d);
    return n;
}

/* Reads name, expecting failure with status and a message containing text. */
static void expect_read_error(const char* name, iseam_status status, const char* text) {
    iseam_mesh* mesh = (iseam_mesh*)0x1;
    iseam_status s = iseam_mesh_read(path(name), &mesh);
    if (s != status || !strstr(iseam_last_error(), text))
        fail_msg("%s: status %s, message '%s'; expected %s and '%s'", name, iseam_status_name(s), iseam_last_error(),
                 iseam_status_name(status), text);
    assert_ptr_equal(mesh, (iseam_mesh*)0x1); /* output untouched */
}

static iseam_mesh* read_ok(const char* name, iseam_mesh_desc* desc) {
    iseam_mesh* mesh = NULL;
    iseam_status s = iseam_mesh_read(path(name), &mesh);
    if (s != ISEAM_STATUS_OK) fail_msg("%s: %s", name, iseam_last_error());
    iseam_mesh_desc_init(desc);
    assert_int_equal(iseam_mesh_get_desc(mesh, desc), ISEAM_STATUS_OK);
    return mesh;
}

/* ------------------------------------------------------------------- OBJ */

static void obj_keeps_polygons_and_per_corner_uvs(void** state) {
    (void)state;
    write_text("poly.obj",
               "# a quad and a triangle sharing an edge\n"
               "mtllib m.mtl\no thing\ng group\ns 1\nusemtl red\n"
               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0.5 0 1\n"
               "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.25 0.75 0\n"
               "vn 0 0 1\n"
               "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
               "f 2/4 5/5 3/1   # trailing comment\n"
               "l 1 2\np 3\n");
    iseam_mesh_desc d;
    iseam_mesh* mesh = read_ok("poly.obj", &d);
    assert_int_equal(d.vertex_count, 5);
    assert_int_equal(d.facet_count, 2);
    assert_int_equal(d.facet_sizes[0], 4);
    assert_int_equal(d.facet_sizes[1], 3);
    const uint32_t corners[7] = {0, 1, 2, 3, 1, 4, 2};
    assert_memory_equal(d.corners, corners, sizeof corners);
    const double uvs[14] = {0, 0, 1, 0, 1, 1, 0, 1, 0, 1, 0.25, 0.75, 0, 0};
    assert_non_null(d.uvs);
    assert_memory_equal(d.uvs, uvs, sizeof uvs);
    assert_true(d.positions[3 * 4 + 1] == 0.5);
    iseam_mesh_destroy(mesh);
}

static void obj_resolves_negative_indices(void** state) {
    (void)state;
    write_text("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf -3/-3 -2/-2 -1/-1\n"
                          "v 1 1 0\nvt 1 1\nf 2/2 -1/-1 3/3\n");
    iseam_mesh_desc d;
    iseam_mesh* mesh = read_ok("neg.obj", &d);
    const uint32_t corners[6] = {0, 1, 2, 1, 3, 2};
    assert_memory_equal(d.corners, corners, sizeof corners);
    assert_true(d.uvs[2 * 4] == 1 && d.uvs[2 * 4 + 1] == 1);
    iseam_mesh_destroy(mesh);
}

static void obj_without_vt_has_no_uvs(void** state) {
    (void)state;
    write_text("nouv.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n");
    iseam_mesh_desc d;
    iseam_mesh* mesh = read_ok("nouv.obj", &d);
    assert_int_equal(d.facet_count, 1);
    assert_null(d.uvs);
    iseam_mesh_destroy(mesh);
}

static void obj_gz_reads_like_plain(void** state) {
    (void)state;
    /* gzip of "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n" */
    static const unsigned char gz[64] = {
        0x1f, 0x8b, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x02, 0x03, 0x2b, 0x53, 0x30, 0x00, 0x41, 0xae,
        0x32, 0x05, 0x43, 0x38, 0x6d, 0x08, 0xa6, 0x0d, 0x20, 0x74, 0x09, 0x44, 0xb8, 0x04, 0xc6, 0x03,
        0x4a, 0x43, 0x04, 0x0d, 0xb9, 0xd2, 0x14, 0x0c, 0xf5, 0x0d, 0x15, 0x8c, 0xf4, 0x8d, 0x14, 0x8c,
        0xf5, 0x8d, 0x15, 0x4c, 0xf4, 0x4d, 0xb8, 0x00, 0x81, 0x29, 0x4d, 0xda, 0x4e, 0x00, 0x00, 0x00};
    write_bytes("quad.obj.gz", gz, sizeof gz);
    iseam_mesh_desc d;
    iseam_mesh* mesh = read_ok("quad.obj.gz", &d);
    assert_int_equal(d.vertex_count, 4);
    assert_int_equal(d.facet_count, 1);
    assert_int_equal(d.facet_sizes[0], 4);
    assert_true(d.uvs[4] == 1 && d.uvs[5] == 1);
    iseam_mesh_destroy(mesh);

    write_bytes("cut.obj.gz", gz, 40); /* the compressed stream ends early */
    expect_read_error("cut.obj.gz", ISEAM_STATUS_INVALID_MESH, "truncated");
}

static void obj_errors_name_file_and_line(void** state) {
    (void)state;
    static const struct {
        const char* text;
        const char* message;
    } cases[] = {
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\nf 1 2 3\n", "bad.obj:6: face has no texture coordinates"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 3\nf 1/1 2/1 3/1\n", "bad.obj:5: face has no texture coordinates"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3/1\n", "bad.obj:5: face mixes corners"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "bad.obj:4: vertex index 0"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "bad.obj:4: vertex index 4 out of range"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "bad.obj:4: vertex index -4 out of range"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n", "bad.obj:5: texture coordinate index 2 out of range"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n", "bad.obj:4: normal index 1 out of range"},
        {"v 0 0 0\nv 1 0 0\n\nf 1 2\n", "bad.obj:4: face with 2 vertices"},
        {"v 0 0 0\nv 1 0x 0\n", "bad.obj:2: malformed number '0x'"},
        {"v 0 0 0\nv 1 0\n", "bad.obj:2: vertex with 2 numbers"},
        {"v 0 0 0\nv 1 NaN 0\n", "bad.obj:2: vertex position is NaN or Inf"},
        {"v 0 0 0\nv 1 1e999 0\n", "bad.obj:2: vertex position '1e999' is out of the range"},
        {"v 0 0 0\nvt 0.5 inf\n", "bad.obj:2: texture coordinate is NaN or Inf"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/ 2/ 3/\n", "bad.obj:4: malformed face corner '1/'"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf1 2 3\n", "bad.obj:4: unknown statement 'f1'"},
        {"v 0 0 0\nv 1 0 0\nv 0 1 0\n# no faces\n", "bad.obj:4: end of file and no faces"},
        {"", "bad.obj: empty file"},
        {"v 0 0 0\n\x7f" "ELF\x01\x02\n", "bad.obj:2: binary data"},
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        write_text("bad.obj", cases[i].text);
        expect_read_error("bad.obj", ISEAM_STATUS_INVALID_MESH, cases[i].message);
    }
    write_bytes("nul.obj", "v 0 0 0\nv 1\0 0 0\n", 17);
    expect_read_error("nul.obj", ISEAM_STATUS_INVALID_MESH, "nul.obj:2: binary data");
}

static void missing_and_unreadable_files_are_io_errors(void** state) {
    (void)state;
    expect_read_error("missing.obj", ISEAM_STATUS_IO_ERROR, "No such file or directory");
    expect_read_error("missing.ply", ISEAM_STATUS_IO_ERROR, "No such file or directory");
    assert_int_equal(mkdir(path("dir.obj"), 0777), 0);
    expect_read_error("dir.obj", ISEAM_STATUS_IO_ERROR, "is a directory");
    write_text("mesh.stl", "solid x\n");
    expect_read_error("mesh.stl", ISEAM_STATUS_INVALID_ARGUMENT, "unknown mesh format");
}

static void obj_reads_100k_facets_fast(void** state) {
    (void)state;
    /* 224 x 224 quads split into 100352 triangles, per-corner vt. */
    const int n = 224;
    FILE* f = fopen(path("big.obj"), "wb");
    int i, j;
    struct timespec t0, t1;
    assert_non_null(f);
    for (j = 0; j <= n; ++j)
        for (i = 0; i <= n; ++i) fprintf(f, "v %.6f %.6f %.6f\n", i / (double)n, j / (double)n, 0.001 * ((i * j) % 7));
    for (j = 0; j <= n; ++j)
        for (i = 0; i <= n; ++i) fprintf(f, "vt %d %d\n", i, j);
    for (j = 0; j < n; ++j)
        for (i = 0; i < n; ++i) {
            int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
            fprintf(f, "f %d/%d %d/%d %d/%d\nf %d/%d %d/%d %d/%d\n", a, a, b, b, c, c, a, a, c, c, d, d);
        }
    assert_int_equal(fclose(f), 0);
    clock_gettime(CLOCK_MONOTONIC, &t0);
    iseam_mesh_desc d;
    iseam_mesh* mesh = read_ok("big.obj", &d);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    print_message("read 100352 facets in %.3f s\n", seconds);
    assert_int_equal(d.facet_count, 2 * n * n);
#if ISEAM_TEST_SLOW_BUILD
    assert_true(seconds < 5.0); /* sanitizers / -O0: only catch pathological slowness */
#else
    assert_true(seconds < 0.5);
#endif
    iseam_mesh_destroy(mesh);
    remove(path("big.obj"));
}

/* ----------------------------------------------------- PLY, OFF, OM */

static void ply_reads_vertex_uvs_per_corner(void** state) {
    (void)state;
    write_text("quad.ply",
               "ply\nformat ascii 1.0\ncomment element face 99 is not a count\nelement vertex 4\n"
               "property float x\nproperty float y\nproperty float z\nproperty float u\nproperty float v\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
               "0 0 0 0 0\n1 0 0 2 0\n1 1 0 2 2\n0 1 0 0 2\n4 0 1 2 3\n");
    iseam_mesh_desc d;
    iseam_mesh* mesh = read_ok("quad.ply", &d);
    assert_int_equal(d.vertex_count, 4);
    assert_int_equal(d.facet_count, 1);
    assert_int_equal(d.facet_sizes[0], 4);
    assert_non_null(d.uvs);
    for (int c = 0; c < 4; ++c) { /* each corner carries its vertex's (u, v) = 2 * (x, y) */
        uint32_t v = d.corners[c];
        assert_true(d.uvs[2 * c] == 2 * d.positions[3 * v] && d.uvs[2 * c + 1] == 2 * d.positions[3 * v + 1]);
    }
    iseam_mesh_destroy(mesh);
}

/* Appends a value of `size` bytes to buf in little- or big-endian order. */
static void put_value(char* buf, size_t* n, const void* p, int size, int big) {
    unsigned char b[8];
    int k;
    memcpy(b, p, (size_t)size);
    for (k = 0; k < size; ++k) buf[(*n)++] = (char)b[big ? size - 1 - k : k];
}

/* Per-corner UVs as a face `texcoord` list (MeshLab's convention): the same
 * square as two triangles whose shared corners carry different UVs, in ascii
 * and in both binary byte orders, with an extra vertex property and an extra
 * element to skip; a list of the wrong length is an error naming the face. */
static void ply_reads_face_texcoord_lists(void** state) {
    static const char* header_fmt =
        "ply\nformat %s 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "property uchar red\nelement face 2\nproperty list uchar int vertex_indices\n"
        "property list uchar float texcoord\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    static const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    static const int faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
    static const float tex[2][6] = {{0, 0, 1, 0, 1, 1}, {5, 5, 6, 6, 5, 6}};
    const char* formats[3] = {"ascii", "binary_little_endian", "binary_big_endian"};
    int k;
    (void)state;
    for (k = 0; k < 3; ++k) {
        char buf[2048];
        size_t n = (size_t)snprintf(buf, sizeof buf, header_fmt, formats[k]);
        int v, f, c;
        iseam_mesh_desc d;
        iseam_mesh* mesh;
#define PUT(ptr, size) put_value(buf, &n, (ptr), (size), k == 2)
        for (v = 0; v < 4; ++v) {
            const unsigned char red = 200;
            if (k == 0) n += (size_t)snprintf(buf + n, sizeof buf - n, "%g %g %g 200\n", xyz[v][0], xyz[v][1], xyz[v][2]);
            else {
                PUT(&xyz[v][0], 4);
                PUT(&xyz[v][1], 4);
                PUT(&xyz[v][2], 4);
                PUT(&red, 1);
            }
        }
        for (f = 0; f < 2; ++f) {
            const unsigned char three = 3, six = 6;
            if (k == 0) {
                n += (size_t)snprintf(buf + n, sizeof buf - n, "3 %d %d %d 6", faces[f][0], faces[f][1], faces[f][2]);
                for (c = 0; c < 6; ++c) n += (size_t)snprintf(buf + n, sizeof buf - n, " %g", tex[f][c]);
                n += (size_t)snprintf(buf + n, sizeof buf - n, "\n");
            } else {
                PUT(&three, 1);
                for (c = 0; c < 3; ++c) PUT(&faces[f][c], 4);
                PUT(&six, 1);
                for (c = 0; c < 6; ++c) PUT(&tex[f][c], 4);
            }
        }
        {
            const int e0 = 0, e1 = 2;
            if (k == 0) n += (size_t)snprintf(buf + n, sizeof buf - n, "0 2\n");
            else {
                PUT(&e0, 4);
                PUT(&e1, 4);
            }
        }
#undef PUT
        write_bytes("tex.ply", buf, n);
        mesh = read_ok("tex.ply", &d);
        assert_int_equal(d.vertex_count, 4);
        assert_int_equal(d.facet_count, 2);
        assert_non_null(d.uvs);
        for (f = 0; f < 2; ++f)
            for (c = 0; c < 3; ++c) {
                assert_int_equal(d.corners[3 * f + c], faces[f][c]);
                assert_true(d.uvs[6 * f + 2 * c] == tex[f][2 * c] && d.uvs[6 * f + 2 * c + 1] == tex[f][2 * c + 1]);
            }
        for (c = 0; c < 12; ++c) assert_true(d.positions[c] == xyz[c / 3][c % 3]);
        iseam_mesh_destroy(mesh);
    }
    write_text("short.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 1\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\n"
               "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 4 0 0 1 0\n");
    expect_read_error("short.ply", ISEAM_STATUS_INVALID_MESH, "face 0: texcoord has 4 values for 3 corners");
}

static void off_reads_polygons(void** state) {
    (void)state;
    write_text("two.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n4 0 1 2 3\n3 1 4 2\n");
    iseam_mesh_desc d;
    iseam_mesh* mesh = read_ok("two.off", &d);
    assert_int_equal(d.vertex_count, 5);
    assert_int_equal(d.facet_count, 2);
    assert_int_equal(d.facet_sizes[0], 4);
    assert_int_equal(d.facet_sizes[1], 3);
    assert_null(d.uvs);
    iseam_mesh_destroy(mesh);
}

static void om_reads_halfedge_uvs(void** state) {
    (void)state;
    /* OpenMesh's writer: one quad (0,0)-(1,1), corner UVs (10,20) (11,21) (12,22) (13,23). */
    static const unsigned char om[169] = {
        0x4f, 0x4d, 0x50, 0x42, 0x04, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x04, 0x00, 0x00, 0x00, 0x00, 0x16,
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3f, 0x00, 0x00,
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x00,
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x00, 0xf8, 0x16, 0x02, 0x01, 0x00, 0x07,
        0x00, 0xff, 0x04, 0x02, 0x00, 0x01, 0x01, 0xff, 0x06, 0x03, 0x00, 0x03, 0x02, 0xff, 0x00, 0x00, 0x00, 0x05,
        0x03, 0xff, 0x58, 0x0e, 0x00, 0x00, 0x30, 0x41, 0x00, 0x00, 0xa8, 0x41, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
        0x00, 0x00, 0x00, 0x00, 0x40, 0x41, 0x00, 0x00, 0xb0, 0x41, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
        0x00, 0x00, 0x50, 0x41, 0x00, 0x00, 0xb8, 0x41, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x00, 0x00,
        0x20, 0x41, 0x00, 0x00, 0xa0, 0x41, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xe0, 0x06, 0x07, 0x01,
        0x03, 0x05, 0xe8, 0x06, 0x06, 0x1c, 0x00};
    write_bytes("quad.om", om, sizeof om);
    iseam_mesh_desc d;
    iseam_mesh* mesh = read_ok("quad.om", &d);
    assert_int_equal(d.vertex_count, 4);
    assert_int_equal(d.facet_count, 1);
    assert_non_null(d.uvs);
    for (int c = 0; c < 4; ++c) { /* corner at vertex v has UV (10 + v, 20 + v) */
        uint32_t v = d.corners[c];
        assert_true(d.uvs[2 * c] == 10.0 + v && d.uvs[2 * c + 1] == 20.0 + v);
    }
    iseam_mesh_destroy(mesh);
}

static void openmesh_non_manifold_is_rejected_with_counts(void** state) {
    (void)state;
    /* Three triangles on edge (0, 1): OpenMesh would duplicate vertices. */
    write_text("nm.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
    expect_read_error("nm.off", ISEAM_STATUS_INVALID_MESH, "non-manifold mesh: the file has 5 vertices and 3 faces");
    write_text("nm.ply",
               "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
               "0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
    {   /* PLY has its own reader, which keeps the file's topology: the build names the edge (as for OBJ). */
        iseam_mesh_desc d;
        iseam_atlas* atlas = NULL;
        iseam_mesh* mesh = read_ok("nm.ply", &d);
        assert_int_equal(iseam_atlas_build(&d, NULL, &atlas), ISEAM_STATUS_INVALID_MESH);
        assert_non_null(strstr(iseam_last_error(), "non-manifold edge"));
        iseam_mesh_destroy(mesh);
    }
    write_text("empty.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
    expect_read_error("empty.off", ISEAM_STATUS_INVALID_MESH, "no faces");
    write_text("cut.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n");
    expect_read_error("cut.off", ISEAM_STATUS_INVALID_MESH, "2 faces");
    write_text("junk.ply", "not a ply\n");
    expect_read_error("junk.ply", ISEAM_STATUS_INVALID_MESH, "not a PLY file");
}

/* ------------------------------------------------------------ write OBJ */

/* A 2x1 strip of quads (a valid GPP with uvs in one grid frame), uvs as given. */
static const double kStripPositions[] = {0, 0, 0.1, 1, 0, 0.2, 2, 0, 0.3, 0, 1, 1.0 / 3, 1, 1, 0.5, 2, 1, 0.7};
static const uint32_t kStripSizes[] = {4, 4};
static const uint32_t kStripCorners[] = {0, 1, 4, 3, 1, 2, 5, 4};

static iseam_mesh_desc strip_desc(const double* uvs) {
    iseam_mesh_desc desc;
    iseam_mesh_desc_init(&desc);
    desc.positions = kStripPositions;
    desc.vertex_count = 6;
    desc.facet_sizes = kStripSizes;
    desc.corners = kStripCorners;
    desc.facet_count = 2;
    desc.uvs = uvs;
    return desc;
}

static void atlas_obj_round_trips_positions_and_uvs_exactly(void** state) {
    (void)state;
    const double uvs[] = {0, 0, 1, 0, 1, 1, 0, 1, 1, 0, 2, 0, 2, 1, 1, 1};
    const double* positions = kStripPositions;
    const uint32_t* corners = kStripCorners;
    iseam_mesh_desc desc = strip_desc(uvs);
    iseam_atlas* atlas = NULL;
    if (iseam_atlas_build(&desc, NULL, &atlas) != ISEAM_STATUS_OK) {
        /* The build pipeline is not this file's subject. */
        print_message("build failed (%s): skipping the OBJ write test\n", iseam_last_error());
        skip();
    }
    assert_int_equal(iseam_atlas_write_obj(atlas, path("atlas.obj")), ISEAM_STATUS_OK);
    assert_false(file_exists("atlas.obj.tmp-iseam"));

    iseam_mesh_desc back;
    iseam_mesh* mesh = read_ok("atlas.obj", &back);
    assert_int_equal(back.vertex_count, 6);
    assert_int_equal(back.facet_count, 2);
    assert_int_equal(back.facet_sizes[0], 4); /* polygons stay polygons */
    assert_int_equal(back.facet_sizes[1], 4);
    assert_memory_equal(back.positions, positions, sizeof kStripPositions); /* shortest round-trip decimals */
    assert_memory_equal(back.corners, corners, sizeof kStripCorners);
    /* vt holds the double itself, not a rounding of it. */
    assert_memory_equal(back.uvs, iseam_atlas_uvs(atlas), 16 * sizeof(double));
    iseam_mesh_destroy(mesh);

    /* A failed write leaves nothing behind. */
    int before = count_entries();
    assert_int_equal(mkdir(path("taken.obj"), 0777), 0);
    assert_int_equal(iseam_atlas_write_obj(atlas, path("taken.obj")), ISEAM_STATUS_IO_ERROR);
    assert_int_equal(iseam_atlas_write_obj(atlas, path("no/such/dir/a.obj")), ISEAM_STATUS_IO_ERROR);
    assert_non_null(strstr(iseam_last_error(), "No such file or directory"));
    assert_int_equal(count_entries(), before + 1); /* only taken.obj itself */
    iseam_atlas_destroy(atlas);
}

/* glTF: a quad strip with its atlas UVs and a PNG texture, written as .glb
 * and .gltf and read back: triangles, vertices welded again at equal
 * positions, UVs with v flipped both ways (equal in float32), the texture
 * embedded byte for byte, the sampler set for the filter. */
static void gltf_round_trips_a_mesh_and_embeds_the_texture(void** state) {
    const double* positions = kStripPositions;
    const uint32_t* corners = kStripCorners;
    const double uvs[] = {0.1, 0.2, 0.4, 0.2, 0.4, 0.7, 0.1, 0.7, 0.5, 0.2, 0.9, 0.2, 0.9, 0.7, 0.5, 0.7};
    uint8_t pixels[4 * 3 * 2];
    iseam_image png = {pixels, 4, 2, 3, ISEAM_FORMAT_UINT8, 0};
    const char* names[2] = {"strip.glb", "strip.gltf"};
    iseam_mesh_desc desc, back;
    int k, n;
    (void)state;
    for (k = 0; k < (int)sizeof pixels; ++k) pixels[k] = (uint8_t)(37 * k);
    assert_int_equal(iseam_image_write(path("texture.png"), &png), ISEAM_STATUS_OK);
    desc = strip_desc(uvs);
    for (n = 0; n < 2; ++n) {
        iseam_mesh* mesh;
        assert_int_equal(iseam_mesh_write_gltf(path(names[n]), &desc, n ? ISEAM_FILTER_NEAREST : ISEAM_FILTER_BILINEAR,
                                               path("texture.png")),
                         ISEAM_STATUS_OK);
        mesh = read_ok(names[n], &back);
        assert_int_equal(back.vertex_count, 6);
        assert_int_equal(back.facet_count, 4); /* two triangles a quad */
        /* Corner order is kept (fans from corner 0): triangle t of quad q is
         * (0, t+1, t+2); vertices are renumbered in order of first use. */
        for (k = 0; k < 12; ++k) {
            static const int corner_of[12] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
            const int c = corner_of[k];
            int d;
            for (d = 0; d < 3; ++d)
                assert_true(back.positions[3 * back.corners[k] + d] == (double)(float)positions[3 * corners[c] + d]);
            assert_true((float)back.uvs[2 * k] == (float)uvs[2 * c]);
            assert_true((float)back.uvs[2 * k + 1] == (float)(1.0 - (double)(float)(1.0 - uvs[2 * c + 1])));
        }
        iseam_mesh_destroy(mesh);
    }
    {
        /* The .glb's JSON chunk names the sampler; its binary chunk holds the PNG. */
        FILE* f = fopen(path("strip.glb"), "rb");
        FILE* t = fopen(path("texture.png"), "rb");
        static char glb[1 << 16], tex[4096];
        size_t glb_n, tex_n, i;
        int found = 0;
        assert_non_null(f);
        assert_non_null(t);
        glb_n = fread(glb, 1, sizeof glb, f);
        tex_n = fread(tex, 1, sizeof tex, t);
        fclose(f), fclose(t);
        assert_true(glb_n > 20 && memcmp(glb, "glTF", 4) == 0);
        glb[glb_n < sizeof glb ? glb_n : sizeof glb - 1] = 0;
        assert_non_null(strstr(glb + 20, "\"magFilter\":9729"));
        assert_non_null(strstr(glb + 20, "\"iseam_filter\":\"bilinear\""));
        assert_non_null(strstr(glb + 20, "\"mimeType\":\"image/png\""));
        for (i = 0; i + tex_n <= glb_n && !found; ++i) found = memcmp(glb + i, tex, tex_n) == 0;
        assert_true(found);
    }
    /* A texture that is neither PNG nor JPEG, and a mesh without UVs: errors, no file. */
    assert_int_equal(iseam_mesh_write_gltf(path("bad.glb"), &desc, ISEAM_FILTER_BILINEAR, path("strip.gltf")),
                     ISEAM_STATUS_INVALID_ARGUMENT);
    desc.uvs = NULL;
    assert_int_equal(iseam_mesh_write_gltf(path("bad.glb"), &desc, ISEAM_FILTER_BILINEAR, NULL),
                     ISEAM_STATUS_INVALID_ARGUMENT);
    assert_false(file_exists("bad.glb"));
    write_text("broken.glb", "glTF this is not");
    expect_read_error("broken.glb", ISEAM_STATUS_INVALID_MESH, "broken.glb");
}

/* --------------------------------------------------------------- images */

static void fill_pattern(void* data, size_t bytes, iseam_format format, uint32_t seed) {
    size_t i;
    uint32_t x = seed * 2654435761u + 1;
    for (i = 0; i < bytes; ++i) {
        x = x * 1664525u + 1013904223u;
        ((unsigned char*)data)[i] = (unsigned char)(x >> 24);
    }
    if (format == ISEAM_FORMAT_HALF) { /* keep halves finite: clear the top exponent bit */
        for (i = 1; i < bytes; i += 2) ((unsigned char*)data)[i] &= 0xbf;
    } else if (format == ISEAM_FORMAT_FLOAT32) { /* finite floats in [-2, 2] */
        for (i = 3; i < bytes; i += 4) ((unsigned char*)data)[i] = (unsigned char)((((unsigned char*)data)[i] & 0x80) | 0x3f);
    }
}

static void images_round_trip_bit_exactly(void** state) {
    (void)state;
    static const struct {
        const char* name;
        iseam_format format;
        uint32_t channels;
    } cases[] = {
        {"rgba8.png", ISEAM_FORMAT_UINT8, 4},  {"ga16.png", ISEAM_FORMAT_UINT16, 2}, {"g8.png", ISEAM_FORMAT_UINT8, 1},
        {"rgb16.tif", ISEAM_FORMAT_UINT16, 3}, {"rgbaf.tif", ISEAM_FORMAT_FLOAT32, 4},
        {"rgbh.exr", ISEAM_FORMAT_HALF, 3},    {"gf.exr", ISEAM_FORMAT_FLOAT32, 1},  {"rgba8.tga", ISEAM_FORMAT_UINT8, 4},
    };
    size_t i;
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const uint32_t w = 13, h = 7;
        const size_t pixel = cases[i].channels * iseam_format_size(cases[i].format);
        const size_t pitch = w * pixel + 5; /* padded rows: row_pitch is honoured */
        unsigned char* data = (unsigned char*)malloc(pitch * h);
        assert_non_null(data);
        fill_pattern(data, pitch * h, cases[i].format, (uint32_t)i);
        iseam_image img = {data, w, h, cases[i].channels, cases[i].format, pitch};
        if (iseam_image_write(path(cases[i].name), &img) != ISEAM_STATUS_OK)
            fail_msg("%s: %s", cases[i].name, iseam_last_error());
        iseam_image back;
        if (iseam_image_read(path(cases[i].name), &back) != ISEAM_STATUS_OK)
            fail_msg("%s: %s", cases[i].name, iseam_last_error());
        assert_int_equal(back.width, w);
        assert_int_equal(back.height, h);
        assert_int_equal(back.channels, cases[i].channels);
        assert_int_equal(back.format, cases[i].format);
        assert_int_equal(back.row_pitch, w * pixel);
        for (uint32_t y = 0; y < h; ++y)
            if (memcmp((unsigned char*)back.data + y * w * pixel, data + y * pitch, w * pixel) != 0)
                fail_msg("%s: row %u differs after the round trip", cases[i].name, y);
        iseam_free(back.data);
        free(data);
    }
}

static void image_write_refuses_what_the_format_cannot_hold(void** state) {
    (void)state;
    static const struct {
        const char* name;
        iseam_format format;
        uint32_t channels;
        const char* message;
    } cases[] = {
        {"lossy.jpg", ISEAM_FORMAT_UINT8, 3, "lossy"},
        {"half.png", ISEAM_FORMAT_HALF, 4, "cannot hold half"},
        {"float.png", ISEAM_FORMAT_FLOAT32, 1, "cannot hold float32"},
        {"u8.exr", ISEAM_FORMAT_UINT8, 4, "cannot hold uint8"},
        {"u16.tga", ISEAM_FORMAT_UINT16, 3, "cannot hold uint16"},
        {"two.bmp", ISEAM_FORMAT_UINT8, 2, "cannot hold 2 channels"},
        {"noext", ISEAM_FORMAT_UINT8, 1, "no file extension"},
        {"image.xyz", ISEAM_FORMAT_UINT8, 1, "no image writer"},
    };
    float pixels[4 * 4 * 4] = {0};
    size_t i;
    int before = count_entries();
    for (i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        iseam_image img = {pixels, 4, 4, cases[i].channels, cases[i].format, 0};
        iseam_status s = iseam_image_write(path(cases[i].name), &img);
        if (s != ISEAM_STATUS_INVALID_ARGUMENT || !strstr(iseam_last_error(), cases[i].message))
            fail_msg("%s: %s '%s', expected '%s'", cases[i].name, iseam_status_name(s), iseam_last_error(),
                     cases[i].message);
    }
    iseam_image img = {pixels, 4, 4, 3, ISEAM_FORMAT_UINT8, 0};
    assert_int_equal(iseam_image_write(path("no/such/dir/a.png"), &img), ISEAM_STATUS_IO_ERROR);
    assert_int_equal(count_entries(), before); /* no file and no temporary left */
}

static void image_read_errors(void** state) {
    (void)state;
    iseam_image img;
    memset(&img, 0, sizeof img);
    assert_int_equal(iseam_image_read(path("missing.png"), &img), ISEAM_STATUS_IO_ERROR);
    assert_non_null(strstr(iseam_last_error(), "No such file or directory"));
    write_text("garbage.png", "this is not a png");
    assert_int_equal(iseam_image_read(path("garbage.png"), &img), ISEAM_STATUS_IO_ERROR);
    assert_non_null(strstr(iseam_last_error(), "garbage.png"));
    assert_null(img.data); /* output untouched */
}

/* Every file the library writes goes through one rule (lib/atomic_file.cpp):
 * a FIFO or other non-regular file in the way is refused, not replaced, and
 * neither the target nor a temporary file is left changed. */
static void writers_refuse_to_replace_a_fifo(void** state) {
    const uint32_t waves = 0;
    iseam_stitch_map* map = NULL;
    uint8_t pixel[4] = {1, 2, 3, 4};
    iseam_image image = {pixel, 1, 1, 4, ISEAM_FORMAT_UINT8, 0};
    struct stat st;
    (void)state;
    assert_int_equal(iseam_stitch_map_create(ISEAM_FILTER_BILINEAR, 4, 4, 1, &waves, NULL, &map), ISEAM_STATUS_OK);
    remove(path("fifo.ism"));
    remove(path("fifo.png"));
    assert_int_equal(mkfifo(path("fifo.ism"), 0600), 0);
    assert_int_equal(mkfifo(path("fifo.png"), 0600), 0);
    assert_int_equal(iseam_stitch_map_save(map, path("fifo.ism")), ISEAM_STATUS_IO_ERROR);
    assert_non_null(strstr(iseam_last_error(), "exists and is not a regular file"));
    assert_int_equal(iseam_image_write(path("fifo.png"), &image), ISEAM_STATUS_IO_ERROR);
    assert_non_null(strstr(iseam_last_error(), "exists and is not a regular file"));
    assert_int_equal(stat(path("fifo.ism"), &st), 0);
    assert_true(S_ISFIFO(st.st_mode));
    assert_int_not_equal(stat(path("fifo.tmp-iseam.ism"), &st), 0);
    remove(path("fifo.ism"));
    remove(path("fifo.png"));
    iseam_stitch_map_destroy(map);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(obj_keeps_polygons_and_per_corner_uvs),
        cmocka_unit_test(obj_resolves_negative_indices),
        cmocka_unit_test(obj_without_vt_has_no_uvs),
        cmocka_unit_test(obj_gz_reads_like_plain),
        cmocka_unit_test(obj_errors_name_file_and_line),
        cmocka_unit_test(missing_and_unreadable_files_are_io_errors),
        cmocka_unit_test(obj_reads_100k_facets_fast),
        cmocka_unit_test(ply_reads_vertex_uvs_per_corner),
        cmocka_unit_test(ply_reads_face_texcoord_lists),
        cmocka_unit_test(off_reads_polygons),
        cmocka_unit_test(om_reads_halfedge_uvs),
        cmocka_unit_test(openmesh_non_manifold_is_rejected_with_counts),
        cmocka_unit_test(atlas_obj_round_trips_positions_and_uvs_exactly),
        cmocka_unit_test(gltf_round_trips_a_mesh_and_embeds_the_texture),
        cmocka_unit_test(images_round_trip_bit_exactly),
        cmocka_unit_test(image_write_refuses_what_the_format_cannot_hold),
        cmocka_unit_test(image_read_errors),
        cmocka_unit_test(writers_refuse_to_replace_a_fifo),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
