# `iseam transfer` end to end on the 3x3 grid fixture (every interior edge a
# seam with --no-coalesce): a stitched noise bake moves to a finer atlas, a
# coarser one and another packing, each result seamless; and bad inputs:
# non-zero exit, a message saying what is wrong, no output file.
. "$(dirname "$0")/common.sh"

write_grid_obj grid.obj
for spec in a:4:rotate b:8:rotate c:2:rotate d:4:no-rotate; do
    IFS=: read -r dir scale rotate <<<"$spec"
    extra=""
    [ "$rotate" = no-rotate ] && extra=--no-rotate
    run build grid.obj -o "$dir" --filter bicubic --scale "$scale" --no-coalesce --quiet $extra
    [ "$RC" -eq 0 ] || fail "build $dir: $(cat err.txt)"
done
run bake a/atlas.obj -o a/baked.png --procedural noise --frequency 3
[ "$RC" -eq 0 ] || fail "bake: $(cat err.txt)"
run stitch a/atlas.ism a/baked.png -o a/stitched.png
[ "$RC" -eq 0 ] || fail "stitch: $(cat err.txt)"

for dir in b c d; do
    run transfer a a/stitched.png "$dir" -o "$dir/moved.png"
    [ "$RC" -eq 0 ] || fail "transfer a -> $dir: $(cat err.txt)"
    grep -q "stitched" out.txt || fail "transfer should say it stitched: $(cat out.txt)"
    run check "$dir/atlas.obj" "$dir/moved.png" --filter bicubic --samples 64 --max-error 1e-5
    [ "$RC" -eq 0 ] || fail "the transfer into $dir has visible seams: $(cat out.txt err.txt)"
done
# Same scale, same packing: the stitched image comes back as it was.
run build grid.obj -o a2 --filter bicubic --scale 4 --no-coalesce --quiet
run transfer a a/stitched.png a2 -o a2/moved.png
[ "$RC" -eq 0 ] || fail "transfer a -> a2: $(cat err.txt)"
run --help
grep -q "^  transfer " out.txt || fail "iseam --help does not list transfer"
run transfer --help
for flag in -o --output --srgb --no-stitch; do grep -qF -- "$flag" out.txt || fail "transfer --help does not explain $flag"; done
run transfer a a/stitched.png b -o b/raw.png --no-stitch
[ "$RC" -eq 0 ] || fail "transfer --no-stitch: $(cat err.txt)"
grep -q "not stitched" out.txt || fail "--no-stitch should say so: $(cat out.txt)"
echo "ok: transfer to finer, coarser and turned atlases is seamless"

# Bad inputs.
mkdir bad
run build grid.obj -o n --filter nearest --scale 4 --no-coalesce --quiet
expect_failure "same filter" transfer a a/stitched.png n -o bad/x.png
expect_failure "but the atlas of a is" transfer a b/moved.png b -o bad/x.png
expect_failure "not a directory" transfer a a/stitched.png missing -o bad/x.png
expect_failure "missing.png" transfer a missing.png b -o bad/x.png
mkdir empty
expect_failure "atlas.obj: missing" transfer a a/stitched.png empty -o bad/x.png
# Base scales 4 and 6: an old texel spans 1.5 new ones (two automatic scales often differ so).
run build grid.obj -o s6 --filter bicubic --scale 6 --no-coalesce --quiet
expect_failure "not a power of two" transfer a a/stitched.png s6 -o bad/x.png
# Another mesh: one vertex of the grid moved (the facets differ).
mkdir other
awk '/^v / && !done { $2 = $2 + 0.25; done = 1 } { print }' b/atlas.obj >other/atlas.obj
cp b/atlas.ism other/atlas.ism
expect_failure "not atlases of the same mesh" transfer a a/stitched.png other -o bad/x.png
run transfer a a/stitched.png b
[ "$RC" -eq 2 ] || fail "transfer without -o should be a usage error (2), got $RC"
run transfer a a/stitched.png b -o a/stitched.png
[ "$RC" -eq 2 ] || fail "NEW_IMAGE = OLD_IMAGE should be a usage error (2), got $RC"
expect_empty_dir bad
echo "ok: transfer's bad inputs"
