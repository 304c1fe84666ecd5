/* A program that uses an installed libiseam: builds an atlas for a 2x1 strip
 * of quads from arrays and prints its size. Compiled once through
 * find_package(iseam) and once through pkg-config (tests/install/test_install.sh). */
#include <iseam/iseam.h>

#include <stdio.h>

int main(void) {
    const double positions[] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0};
    const uint32_t sizes[] = {4, 4};
    const uint32_t corners[] = {0, 1, 4, 3, 1, 2, 5, 4};
    iseam_mesh_desc desc;
    iseam_build_options options;
    iseam_atlas* atlas = NULL;
    iseam_mesh_desc_init(&desc);
    desc.positions = positions;
    desc.vertex_count = 6;
    desc.facet_sizes = sizes;
    desc.corners = corners;
    desc.facet_count = 2;
    iseam_build_options_init(&options);
    options.scale = 4;
    if (iseam_atlas_build(&desc, &options, &atlas) != ISEAM_STATUS_OK) {
        fprintf(stderr, "build failed: %s\n", iseam_last_error());
        return 1;
    }
    printf("iseam %s: atlas %ux%u\n", iseam_version_string(), iseam_atlas_width(atlas), iseam_atlas_height(atlas));
    iseam_atlas_destroy(atlas);
    return 0;
}
