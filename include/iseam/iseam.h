/*
 * iseam — invisible texture seams.
 *
 * From a mesh that carries a grid-preserving parameterization (GPP), iseam
 * builds a standard texture atlas (new per-corner UVs) plus a *stitch map*.
 * After anyone paints or bakes into that atlas, applying the stitch map
 * rewrites the few constrained texels so that the texture, sampled with an
 * ordinary lookup, is exactly continuous across every chart boundary.
 * Method: Ray, Nivoliers, Lefebvre, Lévy, "Invisible Seams", EGSR 2010.
 *
 * Reference
 * =========
 * 1. Simple use
 *      iseam_atlas* atlas;
 *      if (iseam_atlas_build_from_file("mesh.obj", NULL, &atlas) != ISEAM_STATUS_OK)
 *          fprintf(stderr, "%s\n", iseam_last_error());
 *      iseam_atlas_write_obj(atlas, "atlas.obj");
 *      iseam_stitch_map_save(iseam_atlas_stitch_map(atlas), "atlas.ism");
 *      ... paint an image of iseam_atlas_width() x iseam_atlas_height() ...
 *      iseam_stitch_map_apply(iseam_atlas_stitch_map(atlas), 0, &image, NULL);
 *      iseam_atlas_destroy(atlas);
 *
 * 2. Conventions (DESIGN.md §2)
 *    - Texel (i, j) of an atlas of W x H has its centre at uv ((i+½)/W, (j+½)/H);
 *      j counts rows from the bottom (v = 0), as in OBJ and OpenGL. In memory
 *      (iseam_image), row 0 is the *top* row as stored in image files, so
 *      texel (i, j) is at memory row H-1-j. Stitch maps index memory:
 *      index = row * W + column.
 *    - Filters: NEAREST = GL_NEAREST; BILINEAR = GL_LINEAR with clamp to edge;
 *      BIQUADRATIC and BICUBIC = uniform tensor-product B-splines of degree 2
 *      and 3 over the texel grid (see iseam_sample()).
 *
 * 3. Errors: every fallible call returns an iseam_status. iseam_last_error()
 *    gives the message of the last failed call on this thread (naming file,
 *    line, facet or edge). A failed call leaves its outputs untouched.
 *
 * 4. Ownership: inputs are copied unless said otherwise; handles own what
 *    they return until destroyed; iseam_*_destroy(NULL) is a no-op.
 *
 * 5. Thread safety: every function may be called from any thread. Distinct
 *    handles may be used from distinct threads at once; one handle may be
 *    read (the functions taking it as const) from several threads at once; a
 *    handle being destroyed or a runtime being applied is used by one thread
 *    only. iseam_last_error() is per thread. Builds, stitches and OpenCL
 *    runtimes on 8 threads at once are tested under ThreadSanitizer
 *    (tests/test_concurrency.c).
 *
 * 6. Limits: the ISEAM_MAX_* macros below (facets, vertices, corners, corners
 *    per facet, scale, atlas side, stitch levels, terms per row) and the
 *    build's memory budget (iseam_build_options.max_memory) are checked before
 *    the work they bound, with a message giving the figure. Allocations that
 *    fail anyway give ISEAM_STATUS_OUT_OF_MEMORY, never an abort.
 *
 * 7. Memory: everything the library allocates (containers, handles, blobs)
 *    comes from iseam_set_allocator()'s functions, malloc and free by
 *    default. Outside it: the C++ runtime's exception objects and messages on
 *    a failing call, each worker thread's start-up block and stack, the
 *    OpenCL driver's own memory, and OpenMesh's and OpenImageIO's inside the
 *    file readers and writers (docs/embedding.md).
 */
#ifndef ISEAM_H
#define ISEAM_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#  if defined(ISEAM_BUILDING)
#    define ISEAM_API __declspec(dllexport)
#  else
#    define ISEAM_API __declspec(dllimport)
#  endif
#else
#  define ISEAM_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- version */

#define ISEAM_VERSION_MAJOR 0
#define ISEAM_VERSION_MINOR 1
#define ISEAM_VERSION_PATCH 0
#define ISEAM_VERSION_NUMBER (ISEAM_VERSION_MAJOR * 10000 + ISEAM_VERSION_MINOR * 100 + ISEAM_VERSION_PATCH)

/* The version of the library actually loaded, as ISEAM_VERSION_NUMBER. */
ISEAM_API unsigned iseam_version_number(void);
/* "MAJOR.MINOR.PATCH"; static storage. */
ISEAM_API const char* iseam_version_string(void);

/* ----------------------------------------------------------------- errors */

typedef enum iseam_status {
    ISEAM_STATUS_OK = 0,
    ISEAM_STATUS_INVALID_ARGUMENT = 1, /* NULL handle, bad option value, wrong sizes */
    ISEAM_STATUS_IO_ERROR = 2,         /* file missing, unreadable or not writable */
    ISEAM_STATUS_INVALID_MESH = 3,     /* parse error, non-manifold, NaN, missing UVs */
    ISEAM_STATUS_NOT_GRID_PRESERVING = 4, /* a transition is not a quarter turn + integer shift */
    ISEAM_STATUS_LIMIT_EXCEEDED = 5,   /* atlas larger than max size, coordinates overflow */
    ISEAM_STATUS_INVALID_STITCH_MAP = 6, /* corrupted, truncated or inconsistent stitch map */
    ISEAM_STATUS_SIZE_MISMATCH = 7,    /* image size differs from the stitch map */
    ISEAM_STATUS_CANCELLED = 8,        /* the progress callback asked to stop */
    ISEAM_STATUS_OUT_OF_MEMORY = 9,
    ISEAM_STATUS_NO_DEVICE = 10,       /* no OpenCL platform or device */
    ISEAM_STATUS_DEVICE_ERROR = 11,    /* an OpenCL call failed (message has the error number) */
    ISEAM_STATUS_INTERNAL_ERROR = 12,
    ISEAM_STATUS_UNSUPPORTED = 13,     /* not in this build: file formats need ISEAM_WITH_IO=ON */
    ISEAM_STATUS_MAX_ENUM = 0x7fffffff
} iseam_status;

/* Message of the last failed call on the calling thread ("" if none). Valid
 * until the next failing call on this thread. */
ISEAM_API const char* iseam_last_error(void);
/* Constant name of a status, e.g. "ISEAM_STATUS_INVALID_MESH". */
ISEAM_API const char* iseam_status_name(iseam_status status);

/* Free a blob returned by the library (iseam_atlas_report_json ...). NULL is fine. */
ISEAM_API void iseam_free(void* blob);

/* The allocator hook for engines (section 7): allocate returns size bytes
 * aligned like malloc's, or NULL (the call then fails with
 * ISEAM_STATUS_OUT_OF_MEMORY); deallocate frees what allocate returned. Both
 * NULL restore malloc and free. Global: call it before any other iseam
 * function, or when every handle is destroyed and every blob freed
 * (otherwise ISEAM_STATUS_INVALID_ARGUMENT, nothing changes), and not while
 * another thread uses the library. The functions may be called from any
 * thread that calls the library, several at once. */
typedef void* (*iseam_allocate_fn)(size_t size);
typedef void (*iseam_deallocate_fn)(void* ptr);
ISEAM_API iseam_status iseam_set_allocator(iseam_allocate_fn allocate, iseam_deallocate_fn deallocate);

/* ---------------------------------------------------------------- filters */

typedef enum iseam_filter {
    ISEAM_FILTER_NEAREST = 0,
    ISEAM_FILTER_BILINEAR = 1,
    ISEAM_FILTER_BIQUADRATIC = 2,
    ISEAM_FILTER_BICUBIC = 3,
    ISEAM_FILTER_INVALID = -1,  /* what iseam_atlas_filter(NULL) returns */
    ISEAM_FILTER_MAX_ENUM = 0x7fffffff
} iseam_filter;

/* "nearest", "bilinear", "biquadratic", "bicubic"; NULL if out of range. */
ISEAM_API const char* iseam_filter_name(iseam_filter filter);
/* Parses a name as above into *filter. */
ISEAM_API iseam_status iseam_filter_parse(const char* name, iseam_filter* filter);

/* ------------------------------------------------------------------ meshes */

/* Limits, each inclusive; above one a call fails with ISEAM_STATUS_LIMIT_EXCEEDED
 * (ISEAM_STATUS_INVALID_ARGUMENT for option values, ISEAM_STATUS_INVALID_STITCH_MAP
 * for a map) and a message giving the figure, before the work it would take.
 * Corners per facet: several build stages visit a facet's corners once per
 * texel. Facets, vertices and corners: indices are 32-bit; they apply after a
 * quad split too (which makes one facet and four corners per input corner). */
#define ISEAM_MAX_FACET_CORNERS 1024u
#define ISEAM_MAX_FACETS 0x3fffffffu
#define ISEAM_MAX_VERTICES 0x7fffffffu
#define ISEAM_MAX_CORNERS 0x7fffffffu
#define ISEAM_MAX_SCALE 4096u             /* iseam_build_options.scale */
#define ISEAM_MAX_ATLAS_SIDE 65536u       /* iseam_build_options.max_size; stitch map width, height */
#define ISEAM_MAX_STITCH_LEVELS 17u       /* MIP levels of a stitch map (65536 down to 1) */
#define ISEAM_MAX_ROW_TERMS 256u          /* source terms of one stitch map row */

/* A mesh given as plain arrays; nothing is owned. Shapes:
 *   positions      #V by 3 doubles
 *   facet_sizes    #F corner counts (>= 3); NULL means every facet is a triangle
 *   corners        sum(facet_sizes) vertex indices (0-based), facets one after another,
 *                  counter-clockwise seen from outside
 *   uvs            2 doubles per corner (GPP coordinates, grid unit 1), or NULL: a
 *                  pure quad mesh has every quad one grid cell; any other polygon
 *                  mesh is first split into quads (each n-gon into n quads through
 *                  its centroid and edge midpoints), and the atlas's mesh is the
 *                  split one (report: "quad_split": true).
 * Fill with iseam_mesh_desc_init() and set the fields. */
typedef struct iseam_mesh_desc {
    size_t struct_size;          /* sizeof(iseam_mesh_desc) */
    const double* positions;
    size_t vertex_count;
    const uint32_t* facet_sizes;
    const uint32_t* corners;
    size_t facet_count;
    const double* uvs;
} iseam_mesh_desc;

ISEAM_API void iseam_mesh_desc_init(iseam_mesh_desc* desc);

/* A mesh read from a file. */
typedef struct iseam_mesh iseam_mesh;

/* (The file functions — iseam_mesh_read, iseam_atlas_build_from_file,
 * iseam_atlas_write_obj, iseam_mesh_write_gltf, iseam_image_read,
 * iseam_image_write — return ISEAM_STATUS_UNSUPPORTED in a library built
 * with ISEAM_WITH_IO=OFF, which has no third-party dependency.)
 *
 * Reads OBJ (v, vt, f with per-corner vt; .obj.gz too), PLY (vertex u v, or a
 * face texcoord list: per-corner UVs), OFF, OM or glTF
 * 2.0 (.gltf, .glb: every triangle primitive, TEXCOORD_0 as the UVs with v
 * flipped to the bottom-left origin, vertices at bit-identical positions
 * welded back into one; node transforms not applied), by extension. Faces
 * without vt leave the mesh without UVs. Errors name the file and line (or
 * mesh and primitive). */
ISEAM_API iseam_status iseam_mesh_read(const char* path, iseam_mesh** out_mesh);
ISEAM_API void iseam_mesh_destroy(iseam_mesh* mesh);
/* The mesh as arrays, owned by the mesh (uvs NULL when the file had none). */
ISEAM_API iseam_status iseam_mesh_get_desc(const iseam_mesh* mesh, iseam_mesh_desc* out_desc);

/* ------------------------------------------------------------------- build */

/* Progress: stage is a static name ("input", "transitions", "segment", "texels", "classes",
 * "coalesce", "footprints", "seams", "pack", "stitch map"), fraction in [0,1]. Return nonzero to cancel
 * (the build then returns ISEAM_STATUS_CANCELLED). Called on the building thread. */
typedef int (*iseam_progress_fn)(void* user_data, const char* stage, double fraction);

typedef struct iseam_build_options {
    size_t struct_size;        /* sizeof(iseam_build_options) */
    iseam_filter filter;       /* default ISEAM_FILTER_BILINEAR */
    uint32_t scale;            /* base scale k, texels per grid unit; 0 = automatic (default):
                                  the even k in [2, 64] nearest to the one that gives an atlas
                                  side of min(1024, max_size) at a fill ratio of 0.65; halved
                                  while the atlas exceeds max_size (see README) */
    uint32_t max_size;         /* largest atlas side in texels; default 16384 */
    int coalesce;              /* merge one-facet charts (DESIGN §4.6); default 1 */
    double gpp_tolerance;      /* largest accepted transition residual, grid units; default 1e-4 */
    iseam_progress_fn progress; /* default NULL */
    void* progress_user_data;  /* default NULL */
    /* Charts and packing (DESIGN §4.6-4.7). */
    int firewalls;             /* segment the surface into compact disk-like regions whose
                                  boundaries coalescing may not cross; default 1 */
    uint32_t region_facets;    /* target facets per firewall region; 0 = automatic (default) */
    int rotate_charts;         /* let the packer turn charts by quarter turns (keeps the grid); default 1 */
    int power_of_two;          /* round both atlas sides up to powers of two; default 0 */
    int square;                /* make the atlas square; default 0 */
    uint32_t fixed_width;      /* fixed_width and fixed_height both nonzero: exactly this atlas size,
                                  ISEAM_STATUS_LIMIT_EXCEEDED if the charts do not fit; default 0 */
    uint32_t fixed_height;
    uint32_t threads;          /* threads for the stages that run per facet or per chart, at most
                                  1024; 0 = all hardware threads (default). The outputs are
                                  byte-identical for any count. The progress callback is
                                  still called on the building thread only. */
    uint64_t max_memory;       /* memory budget, bytes: before any per-texel work the build
                                  estimates its peak memory from the scale, the facets' GPP
                                  perimeters and the corner count, and fails with
                                  ISEAM_STATUS_LIMIT_EXCEEDED naming the figure if it exceeds
                                  this (an automatic scale is halved first); 0 = half the
                                  machine's physical memory (default), UINT64_MAX = no limit.
                                  An allocation that fails anyway gives
                                  ISEAM_STATUS_OUT_OF_MEMORY. */
    uint32_t mip_levels;       /* seamless MIP levels L, 1 to ISEAM_MAX_STITCH_LEVELS (DESIGN §4.9);
                                  default 1. L > 1: charts are made and packed at the coarsest
                                  seamless level (scale k / 2^(L-1)) and kept for every finer
                                  one; k, max_size (rounded down), fixed sizes and both atlas
                                  sides are multiples of 2^(L-1), the stitch map has one level
                                  per seamless MIP level. An explicit scale or fixed size that
                                  is not a multiple: ISEAM_STATUS_INVALID_ARGUMENT. */
    /* Adaptive resolution (DESIGN §4.5): facet f is sampled at scale * 2^r_f texels per
     * grid unit, r_f its level. Not with mip_levels > 1 (the paper's limit). */
    const uint8_t* facet_levels; /* r_f per input facet (a mesh without UVs that is split into
                                  quads: per input facet, given to each of its quads), NULL =
                                  every level 0 (default) */
    size_t facet_level_count;  /* entries of facet_levels: the input's facet count */
    uint32_t max_level;        /* highest level, 0 to ISEAM_MAX_FACET_LEVEL; default
                                  ISEAM_MAX_FACET_LEVEL */
    double texel_density;      /* > 0: levels from a target texel density (texels per world
                                  unit) instead of facet_levels: r_f is the smallest level whose
                                  texel spacing on the surface (from facet f's 3D area over its
                                  GPP area) is at most 1 / texel_density, clamped to max_level;
                                  ISEAM_TEXEL_DENSITY_AUTO: the area-weighted median facet keeps
                                  level 0 and the scale is chosen so that the atlas aims at the
                                  automatic scale's side; 0 = off (default) */
} iseam_build_options;

#define ISEAM_MAX_FACET_LEVEL 8u
#define ISEAM_TEXEL_DENSITY_AUTO (-1.0)

ISEAM_API void iseam_build_options_init(iseam_build_options* options);

typedef struct iseam_atlas iseam_atlas;

/* Builds the atlas and its stitch map. The mesh arrays are copied; options
 * may be NULL (defaults). On failure *out_atlas is unchanged. */
ISEAM_API iseam_status iseam_atlas_build(const iseam_mesh_desc* mesh, const iseam_build_options* options,
                                         iseam_atlas** out_atlas);
/* Same, reading the mesh with iseam_mesh_read(). */
ISEAM_API iseam_status iseam_atlas_build_from_file(const char* path, const iseam_build_options* options,
                                                   iseam_atlas** out_atlas);
ISEAM_API void iseam_atlas_destroy(iseam_atlas* atlas);

ISEAM_API uint32_t iseam_atlas_width(const iseam_atlas* atlas);
ISEAM_API uint32_t iseam_atlas_height(const iseam_atlas* atlas);
ISEAM_API iseam_filter iseam_atlas_filter(const iseam_atlas* atlas);
ISEAM_API uint32_t iseam_atlas_scale(const iseam_atlas* atlas);
ISEAM_API size_t iseam_atlas_corner_count(const iseam_atlas* atlas);
/* Final UVs, 2 doubles per corner (same corner order as the input), hardware
 * convention. Owned by the atlas. */
ISEAM_API const double* iseam_atlas_uvs(const iseam_atlas* atlas);
/* The same corners in atlas texel space, exact: x = u*W - ½ for the bilinear and
 * bicubic filters, x = u*W for nearest and biquadratic, likewise y. These are
 * dyadic numbers held exactly in doubles; the transition between two facets in
 * texel space is exactly a quarter turn plus an integer shift, and between facets
 * of different levels (adaptive resolution) a quarter turn, a scale 2^(r_q - r_p)
 * and a dyadic shift. Owned by the atlas. */
ISEAM_API const double* iseam_atlas_texel_coords(const iseam_atlas* atlas);
/* Chart index of each facet (#F uint32), owned by the atlas. */
ISEAM_API const uint32_t* iseam_atlas_facet_charts(const iseam_atlas* atlas);
/* Level r_f of each facet (#F uint8, DESIGN §4.5): facet f has scale * 2^r_f texels per
 * grid unit. */
ISEAM_API const uint8_t* iseam_atlas_facet_levels(const iseam_atlas* atlas);
/* The input mesh (positions, facets) with the final UVs; owned by the atlas. */
ISEAM_API iseam_status iseam_atlas_get_mesh(const iseam_atlas* atlas, iseam_mesh_desc* out_desc);
/* The build report (README "report.json": what each field means). Versioned
 * by struct_size: set it to sizeof(iseam_report) before the call; fields are
 * only ever added at the end. Strings point into the atlas (valid while it
 * lives). */
#define ISEAM_REPORT_MAX_STAGES 24
typedef struct iseam_report {
    size_t struct_size;           /* sizeof(iseam_report) */
    const char* version;          /* of the library that built it */
    iseam_filter filter;
    uint32_t scale, width, height;
    int quad_split;               /* a UV-less mesh that was not all quads was split into quads */
    uint64_t facets, vertices, corners, interior_edges, boundary_edges, seam_edges;
    uint64_t singular_vertices, singular_plus_quarter, singular_minus_quarter, singular_half;
    uint64_t degenerate_edges, flipped_facets, degenerate_facets;
    double gpp_max_residual;      /* grid units */
    uint64_t required_texels, border_texels, classes, constrained_texels;
    uint64_t constrained_inner_classes, constrained_inner_texels;
    uint64_t regions, non_disk_regions, firewall_edges;
    uint64_t charts, largest_chart_facets, largest_chart_texels;
    double fill_ratio, texel_utilisation;
    uint64_t memory_estimate_bytes;
    uint32_t stitch_waves;        /* of level 0 */
    uint32_t stage_count;         /* entries of stage_names / stage_seconds, in order */
    const char* stage_names[ISEAM_REPORT_MAX_STAGES];
    double stage_seconds[ISEAM_REPORT_MAX_STAGES];
    /* Seamless MIP levels (iseam_build_options.mip_levels) and, per level l < mip_levels
     * (0 the finest), its size, the rows (constrained texels) and waves of its map. The
     * texel and class counts above are those of level 0. */
    uint32_t mip_levels;
    uint32_t level_width[ISEAM_MAX_STITCH_LEVELS];
    uint32_t level_height[ISEAM_MAX_STITCH_LEVELS];
    uint64_t level_rows[ISEAM_MAX_STITCH_LEVELS];
    uint32_t level_waves[ISEAM_MAX_STITCH_LEVELS];
    /* Adaptive resolution: facets per facet level, and the weighted rows of level 0's
     * map (rows of more than one term or a weight other than 1) and their terms. */
    uint64_t facets_per_level[ISEAM_MAX_FACET_LEVEL + 1];
    uint64_t weighted_rows, weighted_terms;
} iseam_report;
ISEAM_API iseam_status iseam_atlas_get_report(const iseam_atlas* atlas, iseam_report* out_report);
/* The same report as a JSON object (report.json). Free with iseam_free(). */
ISEAM_API char* iseam_atlas_report_json(const iseam_atlas* atlas);
/* Writes the mesh with its final UVs as OBJ (every number the shortest decimal
 * that reads back as the same double: the UVs are exact). Written to a
 * temporary file and renamed, so a failure leaves no file behind. */
ISEAM_API iseam_status iseam_atlas_write_obj(const iseam_atlas* atlas, const char* path);

/* Writes mesh (per-corner UVs required, e.g. an atlas mesh) as glTF 2.0:
 * path ending in .glb (one binary file) or .gltf (JSON, buffers embedded).
 * Polygons become triangle fans; UVs are float32 with v flipped to glTF's
 * top-left origin. texture_path: NULL, or a PNG or JPEG file (the stitched
 * atlas) embedded unchanged as the base colour texture, its sampler NEAREST
 * for ISEAM_FILTER_NEAREST and LINEAR otherwise, clamped; the B-spline
 * filters need the shaders of examples/glsl, which the sampler's extras say.
 * A failure leaves no file behind. */
ISEAM_API iseam_status iseam_mesh_write_gltf(const char* path, const iseam_mesh_desc* mesh, iseam_filter filter,
                                             const char* texture_path);

/* ------------------------------------------------------------ stitch maps */

typedef struct iseam_stitch_map iseam_stitch_map;

/* The atlas's stitch map, owned by the atlas. */
ISEAM_API const iseam_stitch_map* iseam_atlas_stitch_map(const iseam_atlas* atlas);

/* Loads and validates a stitch map file (DESIGN §5): magic, version, sizes,
 * every index, wave order, checksum. Never reads out of bounds. */
ISEAM_API iseam_status iseam_stitch_map_load(const char* path, iseam_stitch_map** out_map);
/* Same, from memory (borrowed during the call). */
ISEAM_API iseam_status iseam_stitch_map_load_memory(const void* data, size_t size, iseam_stitch_map** out_map);
/* Writes the map (temporary file + rename). */
ISEAM_API iseam_status iseam_stitch_map_save(const iseam_stitch_map* map, const char* path);
/* Serialises the map; *out_data is freed with iseam_free(). */
ISEAM_API iseam_status iseam_stitch_map_save_memory(const iseam_stitch_map* map, void** out_data, size_t* out_size);
ISEAM_API void iseam_stitch_map_destroy(iseam_stitch_map* map);

typedef struct iseam_stitch_map_info {
    size_t struct_size;        /* sizeof(iseam_stitch_map_info) */
    iseam_filter filter;
    uint32_t width, height;    /* of level 0 */
    uint32_t levels;           /* seamless MIP levels, >= 1 */
    uint32_t waves;            /* total over levels */
    uint64_t rows;             /* constrained texels, total over levels */
    uint64_t terms;            /* source terms, total over levels */
} iseam_stitch_map_info;

ISEAM_API iseam_status iseam_stitch_map_get_info(const iseam_stitch_map* map, iseam_stitch_map_info* out_info);

/* One wave of one level as CSR arrays, borrowed from the map:
 * row r writes dst[r] = sum over k in [offsets[r], offsets[r+1]) of weights[k] * image[src[k]]. */
typedef struct iseam_wave_view {
    uint32_t rows;
    uint32_t terms;
    const uint32_t* dst;
    const uint32_t* offsets;   /* rows + 1 entries */
    const uint32_t* src;
    const float* weights;
} iseam_wave_view;

ISEAM_API uint32_t iseam_stitch_map_level_waves(const iseam_stitch_map* map, uint32_t level);
ISEAM_API iseam_status iseam_stitch_map_get_wave(const iseam_stitch_map* map, uint32_t level, uint32_t wave,
                                                 iseam_wave_view* out_wave);
/* Builds a map from explicit waves (copied) and validates it like a loaded one:
 * for tools and tests that craft maps. waves_per_level[l] waves for each level;
 * level l has size max(1, width >> l) x max(1, height >> l). */
ISEAM_API iseam_status iseam_stitch_map_create(iseam_filter filter, uint32_t width, uint32_t height, uint32_t levels,
                                               const uint32_t* waves_per_level, const iseam_wave_view* waves,
                                               iseam_stitch_map** out_map);

/* ------------------------------------------------------------------ images */

typedef enum iseam_format {
    ISEAM_FORMAT_UINT8 = 0,
    ISEAM_FORMAT_UINT16 = 1,
    ISEAM_FORMAT_HALF = 2,
    ISEAM_FORMAT_FLOAT32 = 3,
    ISEAM_FORMAT_MAX_ENUM = 0x7fffffff
} iseam_format;

/* Bytes of one channel of a format (0 if out of range). */
ISEAM_API size_t iseam_format_size(iseam_format format);

/* A view of pixels in memory, borrowed. Row 0 is the top row (image-file order). */
typedef struct iseam_image {
    void* data;
    uint32_t width, height;
    uint32_t channels;         /* 1..4 */
    iseam_format format;
    size_t row_pitch;          /* bytes from one row to the next; 0 = tightly packed */
} iseam_image;

/* Reads an image through OpenImageIO (PNG, TIFF, EXR, ...), keeping its channel
 * count (1..4, extra channels dropped) and its format (8 / 16 bit, half, float;
 * others converted to float). *out_data is freed with iseam_free(). */
ISEAM_API iseam_status iseam_image_read(const char* path, iseam_image* out_image);
/* Writes an image (format chosen by extension); temporary file + rename. */
ISEAM_API iseam_status iseam_image_write(const char* path, const iseam_image* image);
/* Writes a MIP chain as one file, levels[0] first and each level max(1, W >> l) x
 * max(1, H >> l) of it with its channels and format: a tiled, MIP-mapped TIFF
 * (.tif, .tiff, .tx: the layout renderers' texture systems read) or OpenEXR
 * (.exr); other extensions: ISEAM_STATUS_INVALID_ARGUMENT. Temporary file +
 * rename: nothing is left behind on failure. */
ISEAM_API iseam_status iseam_image_write_mip_chain(const char* path, const iseam_image* levels, uint32_t count);
/* Reads MIP level `level` of an image file (0: the full-size image, as
 * iseam_image_read() does); a level the file does not have:
 * ISEAM_STATUS_INVALID_ARGUMENT naming the file's level count. */
ISEAM_API iseam_status iseam_image_read_level(const char* path, uint32_t level, iseam_image* out_image);

/* ------------------------------------------------------------- stitching */

typedef struct iseam_stitch_options {
    size_t struct_size;        /* sizeof(iseam_stitch_options) */
    int srgb;                  /* decode sRGB before and encode after weighted rows (uint8 only
                                  matters); copies move bits unchanged. Default 0 */
} iseam_stitch_options;

ISEAM_API void iseam_stitch_options_init(iseam_stitch_options* options);

/* Applies one level of the map in place to an image of that level's size, with
 * the C++ reference path: waves in order; copies move texel bits unchanged;
 * weighted rows convert to float, sum in term order, round to nearest, clamp.
 * An image of another size gives ISEAM_STATUS_SIZE_MISMATCH and is not touched. */
ISEAM_API iseam_status iseam_stitch_map_apply(const iseam_stitch_map* map, uint32_t level, const iseam_image* image,
                                              const iseam_stitch_options* options);

/* A rectangle of texels in memory coordinates: columns [x, x + width), rows
 * [y, y + height), row 0 the top row as in iseam_image. */
typedef struct iseam_rect {
    uint32_t x, y, width, height;
} iseam_rect;

/* Partial re-stitch, for textures that change a little at a time (painting,
 * decals): the image was stitched with this level of the map, then texels
 * inside rects[0..rect_count) changed. Applies only the rows those changes
 * make stale -- rows with a source or the destination in a rectangle, and,
 * wave by wave, rows reading what such a row rewrote -- and leaves the image
 * byte for byte as iseam_stitch_map_apply() of the whole image would. The
 * rows are found through an index of the level (rows by 32x32 tile, readers
 * by row), built on the first call for a level and kept by the handle; a
 * call then costs in proportion to the rows near the rectangles. A rectangle
 * not inside the image is ISEAM_STATUS_INVALID_ARGUMENT (image untouched);
 * empty rectangles and rect_count 0 do nothing. */
ISEAM_API iseam_status iseam_stitch_map_apply_region(const iseam_stitch_map* map, uint32_t level,
                                                     const iseam_image* image, const iseam_rect* rects,
                                                     size_t rect_count, const iseam_stitch_options* options);

/* -------------------------------------------------------------- MIP chains */

/* MIP level l of a W x H image is max(1, W >> l) x max(1, H >> l); a full chain
 * has floor(log2(max(W, H))) + 1 levels, which this returns (0 for an empty size). */
ISEAM_API uint32_t iseam_mip_level_count(uint32_t width, uint32_t height);

/* dst = the next MIP level of src: each texel the average of a 2x2 box, texels
 * (2i, 2j) to (2i+1, 2j+1) of src in memory coordinates (a source side of 1 is
 * repeated; a source side that is odd drops its last column or row). dst must be
 * max(1, width / 2) x max(1, height / 2) with src's channels and format, else
 * ISEAM_STATUS_SIZE_MISMATCH; src and dst sharing a byte: ISEAM_STATUS_INVALID_ARGUMENT.
 * Arithmetic, a b c d in that order (top row first): uint8 / uint16 (a + b + c + d + 2) >> 2;
 * float and half ((a + b) + (c + d)) * 0.25 in float, half rounded to nearest even, a NaN
 * result written as the canonical quiet NaN (as weighted stitch rows do); with
 * options->srgb, uint8 colour channels are decoded to linear, averaged as float and
 * encoded as the weighted rows of a stitch are (alpha, channel 3 of RGBA, as without
 * srgb). The OpenCL runtime gives the same bits. */
ISEAM_API iseam_status iseam_image_downsample(const iseam_image* src, const iseam_image* dst,
                                              const iseam_stitch_options* options);

/* The stitched MIP chain of a painted texture (DESIGN §4.9): levels[0] holds level 0
 * as painted; for l = 0 .. count-1 in order, levels[l] (l > 0) is first filled with
 * iseam_image_downsample() of levels[l-1], then, while l is below the map's seamless
 * levels, stitched with level l of the map. Levels past the seamless ones are
 * ordinary MIP levels. levels[l] must be level l's size of levels[0] with its
 * channels and format (ISEAM_STATUS_SIZE_MISMATCH naming the level, nothing
 * written); count 1 .. iseam_mip_level_count() of level 0 (else INVALID_ARGUMENT; no
 * level but levels[0] is read before count is checked); two levels sharing a byte of
 * memory (rows may interleave, as in a packed MIP atlas): INVALID_ARGUMENT. */
ISEAM_API iseam_status iseam_stitch_map_apply_mip_chain(const iseam_stitch_map* map, const iseam_image* levels,
                                                        uint32_t count, const iseam_stitch_options* options);

/* --------------------------------------------------------------- sampling */

/* The library's sampler (DESIGN §2) at texel-space point (x, y), where texel
 * (i, j) sits at (i, j) for bilinear / bicubic and at (i+½, j+½) for nearest /
 * biquadratic, j counting from the bottom row. Reads image as float (uint8 and
 * uint16 normalised to [0,1]); writes image->channels floats to out. */
ISEAM_API iseam_status iseam_sample(const iseam_image* image, iseam_filter filter, double x, double y, float* out);

/* ------------------------------------------------------------ seam metric */

typedef struct iseam_seam_error_options {
    size_t struct_size;        /* sizeof(iseam_seam_error_options) */
    uint32_t samples_per_edge; /* random parameters per seam edge; default 16 */
    uint64_t seed;             /* default 1 */
} iseam_seam_error_options;

ISEAM_API void iseam_seam_error_options_init(iseam_seam_error_options* options);

typedef struct iseam_seam_error_result {
    size_t seam_edges;         /* interior edges whose two sides have different UVs */
    size_t samples;            /* samples compared (per side pair, per channel counted once) */
    double max_error;          /* largest |difference| over samples and channels, in the
                                  image's normalised units (uint8: 1/255 is one step) */
    double rms_error;
} iseam_seam_error_result;

/* Seam error of a textured mesh (DESIGN §8): for every seam edge, random points
 * on the edge are located on each side by interpolating that side's UVs and the
 * image is sampled there with the filter; the two values are compared. For
 * NEAREST, whose value is ambiguous on texel boundaries, each point is moved by
 * a small offset perpendicular to the edge (a small fraction of a texel of the
 * side whose texels are smaller, where levels differ), mapped to the other side
 * by the similarity the two sides' edge UVs define. */
ISEAM_API iseam_status iseam_seam_error(const iseam_mesh_desc* mesh, const iseam_image* image, iseam_filter filter,
                                        const iseam_seam_error_options* options, iseam_seam_error_result* out_result);

/* ================================================== Baking and rendering
 *
 * Filling an atlas from the surface it covers, and looking at the result.
 * Every texel a facet needs under the filter (its influence square meets the
 * facet, DESIGN §2) gets the value of a field at the texel's 3D surface
 * point: the closest point of the facet's UV triangle to the texel, mapped to
 * 3D by the triangle's barycentric map (polygons as fans from corner 0), so
 * border texels outside the facet get plausible, extrapolated values that
 * stitching then overwrites where they are constrained. A texel needed by
 * several facets reads the nearest one (0 = inside; ties: lower facet). Texels
 * no facet needs are 0. Baked values are RGBA with alpha 1, stored into the
 * output image's channels as R (1 channel), R + A (2), RGB (3), RGBA (4),
 * integers rounded to nearest and clamped. The output image must be allocated
 * by the caller at the atlas size; it is fully overwritten, and left untouched
 * on failure.
 *
 *      iseam_image out = {data, iseam_atlas_width(a), iseam_atlas_height(a), 4, ISEAM_FORMAT_UINT8, 0};
 *      iseam_atlas_bake_procedural(a, "noise", NULL, &out);
 *      iseam_stitch_map_apply(iseam_atlas_stitch_map(a), 0, &out, NULL);
 */

typedef struct iseam_bake_options {
    size_t struct_size;      /* sizeof(iseam_bake_options) */
    double frequency;        /* procedural patterns: cells or stripe periods across pattern_size;
                                default 8 */
    double max_distance;     /* source baking: largest accepted distance from a texel's surface point
                                to the source surface, world units; 0 = 2% of the atlas mesh's
                                bounding-box diagonal (default 0) */
    double pattern_size;     /* the length, in world units, that frequency counts across; 0 = the
                                longest side of the mesh's bounding box, so a pattern looks the same
                                on a model of any size (iseam_pattern_eval, which has no mesh, then
                                counts per world unit); default 0 */
} iseam_bake_options;

ISEAM_API void iseam_bake_options_init(iseam_bake_options* options);

/* Bakes the built-in 3D pattern "checker", "noise" (smooth value noise from a
 * fixed hash: deterministic) or "stripes" into out. mesh: the atlas mesh with
 * its final (hardware-convention) UVs, e.g. from iseam_atlas_get_mesh() or an
 * atlas.obj; filter: the filter the atlas is built for. An unknown pattern
 * gives ISEAM_STATUS_INVALID_ARGUMENT. */
ISEAM_API iseam_status iseam_bake_procedural(const iseam_mesh_desc* mesh, iseam_filter filter, const char* pattern,
                                             const iseam_bake_options* options, const iseam_image* out);
/* Same for an atlas (its mesh, filter and size). */
ISEAM_API iseam_status iseam_atlas_bake_procedural(const iseam_atlas* atlas, const char* pattern,
                                                   const iseam_bake_options* options, const iseam_image* out);
/* The exact value of a pattern at a 3D point (3 doubles): 3 floats, RGB in
 * [0, 1], written to out_rgb; what a baked texel holds at its surface point. */
ISEAM_API iseam_status iseam_pattern_eval(const char* pattern, const iseam_bake_options* options, const double* point,
                                          float* out_rgb);

/* A source surface, borrowed during the call: the same surface as the atlas
 * mesh (the same mesh with other UVs, or a remeshed copy), matched by closest
 * point. With a texture, the source mesh's UVs (hardware convention) are
 * interpolated at the closest point and the texture is read bilinearly
 * (clamp to edge); without one, vertex_colors (#V by 3 floats in [0, 1]) are
 * interpolated barycentrically. */
typedef struct iseam_bake_source {
    size_t struct_size;                /* sizeof(iseam_bake_source) */
    const iseam_mesh_desc* mesh;
    const iseam_image* texture;        /* or NULL */
    const float* vertex_colors;        /* used when texture is NULL */
} iseam_bake_source;

ISEAM_API void iseam_bake_source_init(iseam_bake_source* source);

/* Bakes a source surface into out. A texel point farther than max_distance
 * from the source gives ISEAM_STATUS_INVALID_MESH naming the atlas facet (the
 * source is not the same surface). */
ISEAM_API iseam_status iseam_bake_from_source(const iseam_mesh_desc* mesh, iseam_filter filter,
                                              const iseam_bake_source* source, const iseam_bake_options* options,
                                              const iseam_image* out);

/* Transfer (the paper's editing case, DESIGN §4.5): resamples a painted atlas into
 * another atlas of the same mesh (same facets in the same order, other levels or
 * another packing). old_mesh and new_mesh carry each atlas's final UVs
 * (iseam_atlas_get_mesh(), or atlas.obj), old_image and new_image are the two atlas
 * images (same channels and format), filter the atlas filter. Every texel some facet
 * of the new atlas requires is written from the old texels of that facet: a copy
 * where the facet keeps its texel size, the filter's refinement where it gets finer,
 * the filter's average where it gets coarser; other texels are left as they are.
 * new_map, if not NULL, is then applied (level 0), so the result is seamless. A mesh
 * pair that is not the same facets, or facets whose two UV maps are not related by a
 * quarter turn, a power-of-two scale and a shift: ISEAM_STATUS_INVALID_ARGUMENT
 * naming the facet. */
ISEAM_API iseam_status iseam_transfer(const iseam_mesh_desc* old_mesh, const iseam_image* old_image,
                                      const iseam_mesh_desc* new_mesh, iseam_filter filter,
                                      const iseam_stitch_map* new_map, const iseam_image* new_image,
                                      const iseam_stitch_options* options);
/* The same between two atlases (their meshes, filter and the new atlas's map). */
ISEAM_API iseam_status iseam_atlas_transfer(const iseam_atlas* old_atlas, const iseam_image* old_image,
                                            const iseam_atlas* new_atlas, const iseam_image* new_image,
                                            const iseam_stitch_options* options);

/* Per-vertex colours of a mesh read from a file ("v x y z r g b" in OBJ), #V
 * by 3 floats owned by the mesh; NULL when the file had none. */
ISEAM_API const float* iseam_mesh_vertex_colors(const iseam_mesh* mesh);

typedef struct iseam_render_options {
    size_t struct_size;        /* sizeof(iseam_render_options) */
    iseam_filter filter;       /* how the texture is sampled; default ISEAM_FILTER_BILINEAR */
    double azimuth, elevation; /* camera direction from the centre of the bounding sphere, degrees;
                                  default 30, 20 */
    double fov;                /* vertical field of view, degrees; default 40 */
    int zoom_on_seams;         /* look straight at the longest seam edge, close up; default 0 */
    const char* diff_pattern;  /* non-NULL: colour |texture - pattern at the 3D point| x diff_gain
                                  per channel instead of the texture (no shading); default NULL */
    double diff_gain;          /* default 8 */
    double frequency;          /* of diff_pattern, as in iseam_bake_options; default 8 */
    int shading;               /* Lambert with a head light; default 1 */
    int output_uvs;            /* write the interpolated (u, v, 1) of each covered pixel instead of a
                                  colour, (0, 0, 0) elsewhere (a float32 picture keeps them exact
                                  to float): for checking what the sampler was given; default 0 */
    double pattern_size;       /* of diff_pattern, as in iseam_bake_options; default 0 */
} iseam_render_options;

ISEAM_API void iseam_render_options_init(iseam_render_options* options);

/* Renders mesh (hardware-convention UVs into texture) in software: z-buffer,
 * perspective camera framing the bounding sphere, perspective-correct UVs, and
 * the library's sampler (iseam_sample()) for the filter, so the picture is what
 * hardware filtering shows. out: caller-allocated picture (its size is the
 * picture size; 3 or 4 channels; alpha 1), row 0 at the top; background grey
 * 0.2. */
ISEAM_API iseam_status iseam_render(const iseam_mesh_desc* mesh, const iseam_image* texture,
                                    const iseam_render_options* options, const iseam_image* out);

/* ============================================== end Baking and rendering */

/* ====================================================== Runtime (OpenCL)
 *
 * Applies stitch maps with OpenCL kernels (DESIGN §6): one launch per wave,
 * waves in order on an in-order queue, the same arithmetic as
 * iseam_stitch_map_apply(), so the results are bit-identical on conforming
 * devices (float products and sums correctly rounded, float denormals kept).
 * That arithmetic, on both paths: uint8 / uint16 read as v / 255.0f and
 * v / 65535.0f, half exactly; weighted sums in term order without fused
 * multiply-add; integer results scaled, clamped and rounded half to even;
 * half results rounded to nearest even; a NaN result is written as the
 * canonical quiet NaN. With the sRGB option, uint8 channels 0-2 are decoded
 * to linear and re-encoded (the alpha of RGBA stays linear, as in
 * GL_SRGB8_ALPHA8). Copies move bits.
 *
 *      iseam_runtime* rt;
 *      if (iseam_runtime_create(NULL, &rt) != ISEAM_STATUS_OK) {    // GPU if any, else CPU
 *          ... ISEAM_STATUS_NO_DEVICE: use iseam_stitch_map_apply() instead ...
 *      }
 *      iseam_device_map* dmap;
 *      iseam_runtime_upload(rt, map, &dmap);                       // once
 *      iseam_runtime_apply(rt, dmap, 0, &image, NULL);             // per frame, host memory
 *      iseam_device_map_destroy(dmap);
 *      iseam_runtime_destroy(rt);
 *
 * OpenCL handles (cl_context, cl_command_queue, cl_mem) pass as void* so this
 * header needs no OpenCL headers. The library does not link an OpenCL loader:
 * it opens one on first use ($ISEAM_OPENCL_LIBRARY if set, else
 * libOpenCL.so.1, OpenCL.dll or the macOS framework); without one every
 * runtime call answers as on a machine without a platform (no devices,
 * ISEAM_STATUS_NO_DEVICE saying no loader was found). The kernels are embedded in the library; the
 * program is built once per (context, device) and shared by every runtime on
 * that pair while one of them lives. OpenCL failures give
 * ISEAM_STATUS_DEVICE_ERROR with the OpenCL error number and name (and the
 * build log for a failed program build). A runtime may be used by one thread
 * at a time; distinct runtimes may be used from distinct threads. */

typedef enum iseam_device_type {
    ISEAM_DEVICE_DEFAULT = 0,     /* choose: the first GPU, else the first CPU, else the first device */
    ISEAM_DEVICE_GPU = 1,
    ISEAM_DEVICE_CPU = 2,
    ISEAM_DEVICE_ACCELERATOR = 3,
    ISEAM_DEVICE_ANY = 4,         /* the first device of any type (also: type of other devices) */
    ISEAM_DEVICE_MAX_ENUM = 0x7fffffff
} iseam_device_type;

typedef struct iseam_device_info {
    size_t struct_size;           /* sizeof(iseam_device_info), set by the caller */
    uint32_t index;               /* position in the device list (platform order, then device order) */
    iseam_device_type type;       /* GPU, CPU, ACCELERATOR, or ANY for other kinds */
    char name[256];               /* CL_DEVICE_NAME, NUL-terminated (truncated if longer) */
    char platform[256];           /* CL_PLATFORM_NAME */
    char version[128];            /* CL_DEVICE_VERSION, e.g. "OpenCL 3.0 PoCL ..." */
    uint32_t compute_units;
    uint64_t global_memory;       /* bytes */
} iseam_device_info;

/* Number of OpenCL devices on all platforms; 0 (and ISEAM_STATUS_OK) when
 * there is no platform. */
ISEAM_API iseam_status iseam_device_count(size_t* out_count);
/* Device `index` of that list; out->struct_size must be set. */
ISEAM_API iseam_status iseam_device_get_info(size_t index, iseam_device_info* out);

typedef struct iseam_runtime_options {
    size_t struct_size;           /* sizeof(iseam_runtime_options) */
    iseam_device_type device_type; /* default ISEAM_DEVICE_DEFAULT */
    int32_t device_index;         /* >= 0: that entry of the device list, overriding type and name;
                                     default -1 */
    const char* device_name;      /* case-insensitive substring of the device or platform name
                                     (borrowed during the call); default NULL (any) */
} iseam_runtime_options;

ISEAM_API void iseam_runtime_options_init(iseam_runtime_options* options);

typedef struct iseam_runtime iseam_runtime;

/* Creates a context and an in-order queue on the chosen device and builds
 * (or reuses) the program. options NULL = defaults. No platform or no
 * matching device: ISEAM_STATUS_NO_DEVICE with a message saying what was
 * found. On failure *out_runtime is unchanged. */
ISEAM_API iseam_status iseam_runtime_create(const iseam_runtime_options* options, iseam_runtime** out_runtime);
/* A runtime on the application's own cl_context and cl_command_queue (the
 * queue's device is used; the queue must be in-order). Both are retained
 * until iseam_runtime_destroy(). */
ISEAM_API iseam_status iseam_runtime_create_from_cl(void* context, void* command_queue,
                                                    iseam_runtime** out_runtime);
/* Waits for the runtime's pending work, then releases it. NULL is fine. */
ISEAM_API void iseam_runtime_destroy(iseam_runtime* runtime);

typedef struct iseam_runtime_info {
    size_t struct_size;           /* sizeof(iseam_runtime_info), set by the caller */
    iseam_device_info device;     /* the runtime's device (index is its position in the device list) */
    int owns_context;             /* 1: created by iseam_runtime_create(); 0: the application's */
    int program_reused;           /* 1: the program was already built for this context and device */
    uint64_t program_builds;      /* OpenCL programs this process has built so far, all runtimes */
    void* context;                /* the runtime's cl_context and cl_command_queue, borrowed */
    void* command_queue;
} iseam_runtime_info;

ISEAM_API iseam_status iseam_runtime_get_info(const iseam_runtime* runtime, iseam_runtime_info* out_info);

/* A stitch map uploaded to a runtime's context: every level and wave, in
 * device buffers, reused across calls. It may outlive the runtime, but is
 * only usable by runtimes on the same cl_context. */
typedef struct iseam_device_map iseam_device_map;

ISEAM_API iseam_status iseam_runtime_upload(iseam_runtime* runtime, const iseam_stitch_map* map,
                                            iseam_device_map** out_map);
ISEAM_API void iseam_device_map_destroy(iseam_device_map* map);

/* Applies one level in place to an image in host memory, like
 * iseam_stitch_map_apply(), and returns when the image holds the result.
 * Size mismatch: ISEAM_STATUS_SIZE_MISMATCH, image untouched. On
 * ISEAM_STATUS_DEVICE_ERROR the image may be partly stitched. */
ISEAM_API iseam_status iseam_runtime_apply(iseam_runtime* runtime, const iseam_device_map* map, uint32_t level,
                                           const iseam_image* image, const iseam_stitch_options* options);

/* Partial re-stitch of an image in host memory, as iseam_stitch_map_apply_region()
 * (bit-identical to a full iseam_runtime_apply()). The first region call for
 * a level reads that level's rows back from the device and indexes them; the
 * device map keeps both from then on (about the size of the level in the
 * .ism, and the index). The selected rows, being few, are applied on the
 * host with the arithmetic the kernels reproduce: sending a whole image to a
 * device and back for them would cost more than the rows. For images that
 * live on the device, see iseam_runtime_apply_cl_buffer_region(). */
ISEAM_API iseam_status iseam_runtime_apply_region(iseam_runtime* runtime, const iseam_device_map* map,
                                                  uint32_t level, const iseam_image* image, const iseam_rect* rects,
                                                  size_t rect_count, const iseam_stitch_options* options);

/* An image in an application-owned cl_mem buffer (borrowed). */
typedef struct iseam_cl_image {
    void* buffer;                 /* cl_mem of the runtime's context, not CL_MEM_READ_ONLY */
    size_t offset;                /* bytes from the buffer's start to row 0 */
    uint32_t width, height;
    uint32_t channels;            /* 1..4 */
    iseam_format format;
    size_t row_pitch;             /* bytes; 0 = tightly packed */
} iseam_cl_image;

/* Enqueues the level's waves on the runtime's queue and returns without
 * waiting: nothing is copied to or from the host. Later work on the same
 * (in-order) queue sees the result; iseam_runtime_finish() waits for it.
 * The buffer must hold offset + (height-1)*row_pitch + width*pixel bytes. */
ISEAM_API iseam_status iseam_runtime_apply_cl_buffer(iseam_runtime* runtime, const iseam_device_map* map,
                                                     uint32_t level, const iseam_cl_image* image,
                                                     const iseam_stitch_options* options);
/* Partial re-stitch of an image in a cl_mem buffer (a texture painted on the
 * device): the rows the rectangles make stale, selected on the host as in
 * iseam_stitch_map_apply_region(), run with the usual kernels on the map
 * already on the device; only the selection goes there (the rows' indices,
 * or for a level of one copy wave the copies themselves: a few bytes per
 * row, written into a buffer the runtime keeps, without waiting). Enqueued
 * like iseam_runtime_apply_cl_buffer(). The result equals a full
 * iseam_runtime_apply_cl_buffer() of the changed image, bit for bit. */
ISEAM_API iseam_status iseam_runtime_apply_cl_buffer_region(iseam_runtime* runtime, const iseam_device_map* map,
                                                           uint32_t level, const iseam_cl_image* image,
                                                           const iseam_rect* rects, size_t rect_count,
                                                           const iseam_stitch_options* options);
/* iseam_stitch_map_apply_mip_chain() on the device, bit for bit the same: images
 * in host memory are uploaded once (level 0), downsampled and stitched on the
 * device and every level read back before the call returns (rows' padding is not
 * written). Bad arguments: as the reference, nothing written; on
 * ISEAM_STATUS_DEVICE_ERROR the levels may be partly written. */
ISEAM_API iseam_status iseam_runtime_apply_mip_chain(iseam_runtime* runtime, const iseam_device_map* map,
                                                     const iseam_image* levels, uint32_t count,
                                                     const iseam_stitch_options* options);
/* The same for levels in cl_mem buffers (levels[0] painted on the device), enqueued
 * like iseam_runtime_apply_cl_buffer(): nothing is copied to or from the host. Levels
 * may share one buffer at different offsets; every buffer is checked (context, size,
 * not read-only, messages naming the level) before anything is enqueued. */
ISEAM_API iseam_status iseam_runtime_apply_mip_chain_cl_buffer(iseam_runtime* runtime, const iseam_device_map* map,
                                                               const iseam_cl_image* levels, uint32_t count,
                                                               const iseam_stitch_options* options);
/* Waits until everything enqueued on the runtime's queue has completed. */
ISEAM_API iseam_status iseam_runtime_finish(iseam_runtime* runtime);

/* ================================================== end Runtime (OpenCL) */

#ifdef __cplusplus
}
#endif

#endif /* ISEAM_H */
