# End to end on the valid grid: build without coalescing (every interior edge
# stays a seam), paint random texels, stitch, and check that the seams become
# invisible (DESIGN §8: copies are exact) while the unstitched image's are not.
# Also: stitching twice changes nothing.
#
# Allowed error: nearest 0. Bilinear 2e-6 (1/2000 of an 8-bit step), not 0:
# atlas.obj stores each vt rounded to float32 (iseam.h), so the two sides of a
# seam locate a sample point up to ~W * 2^-24 texels apart, and the bilinear
# field moves by up to that much over such a step (~2e-7 here; the same
# mesh's double UVs from iseam_atlas_get_mesh() give exactly 0).
. "$(dirname "$0")/common.sh"

write_grid_obj grid.obj
for case in bilinear:2e-6 nearest:0; do
    filter=${case%%:*}
    allowed=${case#*:}
    run build grid.obj -o "$filter" --filter "$filter" --scale 2 --no-coalesce
    [ "$RC" -eq 0 ] || fail "build --filter $filter: $(cat err.txt)"
    grep -q "9 charts" out.txt || fail "--no-coalesce should give 9 charts: $(cat out.txt)"
    w=$(json_int width "$filter/report.json")
    h=$(json_int height "$filter/report.json")
    [ -n "$w" ] && [ -n "$h" ] || fail "no width/height in $filter/report.json"
    write_random_image "$filter/painted.png" "$w" "$h"

    run check "$filter/atlas.obj" "$filter/painted.png" --filter "$filter"
    [ "$RC" -eq 0 ] || fail "check of the painted image: $(cat err.txt)"
    edges=$(sed -n 's/^seam edges *\([0-9]*\).*/\1/p' out.txt)
    [ "${edges:-0}" -eq 12 ] || fail "expected 12 seam edges, got '$edges': $(cat out.txt)"
    grep -Eq '^max error +0 ' out.txt && fail "random texels already seamless? $(cat out.txt)"

    run stitch "$filter/atlas.ism" "$filter/painted.png" -o "$filter/stitched.png"
    [ "$RC" -eq 0 ] || fail "stitch: $(cat err.txt)"
    run check "$filter/atlas.obj" "$filter/stitched.png" --filter "$filter" --samples 64 --max-error "$allowed"
    cat out.txt
    [ "$RC" -eq 0 ] || fail "$filter: seams still visible after stitching: $(cat out.txt err.txt)"
    if [ "$allowed" = 0 ]; then
        grep -Eq '^max error +0 ' out.txt || fail "$filter: max error is not 0: $(cat out.txt)"
    fi

    # glTF export: the mesh with the stitched texture embedded; a texture that is
    # not PNG or JPEG is refused and leaves no file.
    run export "$filter" "$filter/stitched.png" -o "$filter/atlas.glb"
    [ "$RC" -eq 0 ] || fail "export: $(cat err.txt)"
    [ "$(head -c 4 "$filter/atlas.glb")" = glTF ] || fail "$filter/atlas.glb is not a binary glTF"
    run export "$filter" "$filter/atlas.ism" -o "$filter/bad.glb"
    [ "$RC" -ne 0 ] && [ ! -e "$filter/bad.glb" ] || fail "export of a non-image texture: rc $RC"
    grep -q "PNG or JPEG" err.txt || fail "export error does not say what is wrong: $(cat err.txt)"

    # --region: rectangles that cover the whole image select every row, so
    # from the painted image they give the full stitch (on both paths).
    half=$((h / 2))
    for device in cpu auto; do
        run stitch "$filter/atlas.ism" "$filter/painted.png" -o "$filter/region.png" --device "$device" \
            --region "0,0,$w,$half" --region "0,$half,$w,$((h - half))"
        [ "$RC" -eq 0 ] || fail "stitch --region ($device): $(cat err.txt)"
        cmp -s "$filter/stitched.png" "$filter/region.png" || fail "$filter: --region over the whole image ($device) differs from a full stitch"
    done
    run stitch "$filter/atlas.ism" "$filter/painted.png" -o "$filter/bad-region.png" --region "0,0,$((w + 1)),1"
    [ "$RC" -ne 0 ] && [ ! -e "$filter/bad-region.png" ] || fail "--region outside the image: rc $RC"
    grep -q "not inside the ${w}x${h} image" err.txt || fail "--region outside: unclear message: $(cat err.txt)"
    run stitch "$filter/atlas.ism" "$filter/painted.png" -o "$filter/bad-region.png" --region 1,2,3
    [ "$RC" -eq 2 ] && [ ! -e "$filter/bad-region.png" ] || fail "--region 1,2,3: rc $RC"
    grep -q "expects X,Y,W,H" err.txt || fail "--region 1,2,3: unclear message: $(cat err.txt)"

    run stitch "$filter/atlas.ism" "$filter/stitched.png" -o "$filter/twice.png"
    [ "$RC" -eq 0 ] || fail "second stitch: $(cat err.txt)"
    cmp -s "$filter/stitched.png" "$filter/twice.png" || fail "$filter: a second stitch changed the image"
done
# --quiet: nothing but errors, on either stream.
run build grid.obj -o quiet --quiet
[ "$RC" -eq 0 ] && [ ! -s out.txt ] && [ ! -s err.txt ] || fail "build --quiet printed: $(cat out.txt err.txt)"
echo "PASS: stitch_roundtrip"
