# `iseam bake` and `iseam render` end to end on the 3x3 grid fixture: bake a
# pattern, stitch it, check the seams (bicubic: required border texels lie
# outside the facets, so the unstitched bake is not seamless and the stitched
# one is, up to the float32 rounding of atlas.obj's vt, see stitch_roundtrip.sh),
# re-bake it into another atlas, bake vertex colours, render; and bad inputs:
# non-zero exit, a clear message, no output file.
. "$(dirname "$0")/common.sh"

write_grid_obj grid.obj
run build grid.obj -o a --filter bicubic --scale 4 --no-coalesce --quiet
[ "$RC" -eq 0 ] || fail "build: $(cat err.txt)"

run bake a/atlas.obj -o a/baked.png --procedural noise --frequency 3
[ "$RC" -eq 0 ] || fail "bake --procedural: $(cat err.txt)"
[ -s a/baked.png ] || fail "bake wrote no a/baked.png"
run check a/atlas.obj a/baked.png --filter bicubic --max-error 1e-5
[ "$RC" -ne 0 ] || fail "the unstitched bicubic bake is already seamless? $(cat out.txt)"
run stitch a/atlas.ism a/baked.png -o a/stitched.png
[ "$RC" -eq 0 ] || fail "stitch: $(cat err.txt)"
run check a/atlas.obj a/stitched.png --filter bicubic --samples 64 --max-error 1e-5
[ "$RC" -eq 0 ] || fail "stitched bake has visible seams: $(cat out.txt err.txt)"
echo "ok: bake + stitch is seamless: $(grep 'max error' out.txt)"

# Re-bake the stitched texture into a nearest atlas of the same mesh.
run build grid.obj -o b --filter nearest --scale 3 --quiet
[ "$RC" -eq 0 ] || fail "build b: $(cat err.txt)"
run bake b/atlas.obj --from a/atlas.obj --texture a/stitched.png -o b/rebaked.exr
[ "$RC" -eq 0 ] || fail "bake --from: $(cat err.txt)"
[ -s b/rebaked.exr ] || fail "no b/rebaked.exr"

# Vertex colours: the grid with a colour per vertex.
awk '/^v / { print $0, "0.8 0.4 0.2"; next } { print }' grid.obj >colored.obj
run bake b/atlas.obj --from colored.obj --vertex-colors -o b/colors.png
[ "$RC" -eq 0 ] || fail "bake --vertex-colors: $(cat err.txt)"

run render a/atlas.obj a/stitched.png -o pic.png --size 64x48
[ "$RC" -eq 0 ] || fail "render: $(cat err.txt)"
[ -s pic.png ] || fail "no pic.png"
run render a/atlas.obj a/stitched.png -o zoom.png --size 64x48 --zoom-on-seams --diff-procedural noise --frequency 3
[ "$RC" -eq 0 ] || fail "render --zoom-on-seams --diff-procedural: $(cat err.txt)"
grep -q "bicubic" out.txt || fail "render should take the filter from a/atlas.ism: $(cat out.txt)"

# Bad inputs.
mkdir bad
expect_failure "unknown pattern 'plaid'" bake a/atlas.obj -o bad/x.png --procedural plaid
expect_failure "missing.png" bake b/atlas.obj --from a/atlas.obj --texture missing.png -o bad/x.png
awk '/^v / { $2 = $2 + 50 } { print }' a/atlas.obj >far.obj
expect_failure "same surface" bake b/atlas.obj --from far.obj --texture a/stitched.png -o bad/x.png
expect_failure "no per-vertex colours" bake b/atlas.obj --vertex-colors -o bad/x.png
expect_failure "no atlas.ism" bake grid.obj --procedural noise -o bad/x.png
expect_failure "missing.png" render a/atlas.obj missing.png -o bad/x.png
expect_failure "unknown pattern" render a/atlas.obj a/stitched.png -o bad/x.png --diff-procedural plaid
run bake a/atlas.obj -o bad/x.png
[ "$RC" -eq 2 ] || fail "bake without a source should be a usage error (2), got $RC"
expect_empty_dir bad
echo "ok: bake and render"
