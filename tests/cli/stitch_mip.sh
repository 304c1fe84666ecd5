# Seamless MIP levels from the command line (issue 13): build with
# --mip-levels 2, paint random texels, then
#   * stitch --mip-dir: one image per level of the whole chain; levels 0 and 1
#     (the seamless ones) are seamless for bilinear (`iseam check` measures
#     any level: the UVs are the same at every level), level 2 is not;
#   * stitch --mip -o .tx / .tif / .exr: one MIP-mapped file whose levels are
#     those of --mip-dir;
#   * stitch --level 1: one level on its own, idempotent on a stitched level,
#     making an unstitched level 1 seamless;
#   * bad values of every flag: usage errors (exit 2) or errors naming what to
#     change (exit 1), and no output left.
# Allowed error 2e-6, as in stitch_roundtrip.sh (float32 vt in atlas.obj).
. "$(dirname "$0")/common.sh"
command -v oiiotool >/dev/null 2>&1 || skip "oiiotool (openimageio-tools) is not installed"

# A level of a MIP-mapped file as a PNG, and the comparison of two images'
# raw values (alpha unassociated: no premultiplication rounding).
RAW="--iconfig oiio:UnassociatedAlpha 1"
extract_level() { # FILE LEVEL OUT
    # shellcheck disable=SC2086
    oiiotool $RAW "$1" --selectmip "$2" -d uint8 -o "$3" || fail "oiiotool could not read level $2 of $1"
}
same_image() { # A B
    # shellcheck disable=SC2086
    oiiotool $RAW "$1" $RAW "$2" --diff --fail 0 >/dev/null 2>&1
}
# The sizes iinfo lists for a MIP-mapped file ("18x18 9x9 ...").
mip_sizes() {
    iinfo -v "$1" | sed -n 's/^ *MIP-map levels: *//p'
}

write_grid_obj grid.obj
run build grid.obj -o atlas --scale 4 --mip-levels 2 --no-coalesce
[ "$RC" -eq 0 ] || fail "build --mip-levels 2: $(cat err.txt)"
grep -q "2 seamless MIP levels" out.txt || fail "build summary does not give the MIP levels: $(cat out.txt)"
[ "$(json_int mip_levels atlas/report.json)" = 2 ] || fail "report.json lacks \"mip_levels\": 2"
w=$(json_int width atlas/report.json)
h=$(json_int height atlas/report.json)
[ $((w % 2)) -eq 0 ] && [ $((h % 2)) -eq 0 ] || fail "atlas ${w}x${h}: sides are not multiples of 2"
w1=$((w / 2)) h1=$((h / 2))
levels=1
for ((m = (w > h ? w : h); m > 1; m /= 2)); do levels=$((levels + 1)); done
write_random_image painted.png "$w" "$h"

# --mip-dir: the whole chain, level0.png ... in the input's format.
run stitch atlas/atlas.ism painted.png --mip-dir mips --device cpu
[ "$RC" -eq 0 ] || fail "stitch --mip-dir: $(cat err.txt)"
[ "$(ls mips | wc -l)" -eq "$levels" ] || fail "mips/ should hold $levels levels: $(ls mips | tr '\n' ' ')"
for ((l = 0; l < levels; ++l)); do [ -f "mips/level$l.png" ] || fail "no mips/level$l.png"; done
run stitch atlas/atlas.ism painted.png -o stitched.png
[ "$RC" -eq 0 ] || fail "stitch: $(cat err.txt)"
same_image stitched.png mips/level0.png || fail "level 0 of --mip-dir differs from a plain stitch"
for l in 0 1; do
    run check atlas/atlas.obj "mips/level$l.png" --samples 64 --max-error 2e-6
    [ "$RC" -eq 0 ] || fail "seamless level $l is not seamless: $(cat out.txt err.txt)"
done
run check atlas/atlas.obj mips/level2.png
grep -Eq '^max error +0 ' out.txt && fail "level 2 is past the seamless levels, yet seamless? $(cat out.txt)"

# --mip -o: one MIP-mapped file, the same levels.
for out in chain.tx chain.tif; do
    run stitch atlas/atlas.ism painted.png --mip -o "$out"
    [ "$RC" -eq 0 ] || fail "stitch --mip -o $out: $(cat err.txt)"
    sizes=$(mip_sizes "$out")
    [ "$(echo "$sizes" | wc -w)" -eq "$levels" ] || fail "$out has levels '$sizes', expected $levels"
    case $sizes in "${w}x${h} ${w1}x${h1} "*) ;; *) fail "$out: levels '$sizes'" ;; esac
    iinfo -v "$out" | grep -q 'textureformat: "Plain Texture"' || fail "$out is not a texture (maketx layout)"
    for ((l = 0; l < levels; ++l)); do
        extract_level "$out" "$l" "got$l.png"
        same_image "got$l.png" "mips/level$l.png" || fail "level $l of $out differs from mips/level$l.png"
    done
done
# Both at once, on the OpenCL path when there is one (auto), and a shorter chain.
run stitch atlas/atlas.ism painted.png --mip -o both.tx --mip-dir both --mip-count 3
[ "$RC" -eq 0 ] || fail "stitch --mip -o --mip-dir --mip-count 3: $(cat err.txt)"
[ "$(ls both | tr '\n' ' ')" = "level0.png level1.png level2.png " ] || fail "both/: $(ls both | tr '\n' ' ')"
[ "$(mip_sizes both.tx | wc -w)" -eq 3 ] || fail "both.tx: levels '$(mip_sizes both.tx)', expected 3"
for l in 0 1 2; do
    same_image "both/level$l.png" "mips/level$l.png" || fail "--mip-count 3 (auto device): level $l differs"
done
# OpenEXR: float pixels, the whole chain.
oiiotool painted.png -d float -o painted.exr || fail "oiiotool could not make painted.exr"
run stitch atlas/atlas.ism painted.exr --mip -o chain.exr --mip-dir exr_levels
[ "$RC" -eq 0 ] || fail "stitch --mip -o chain.exr: $(cat err.txt)"
[ "$(mip_sizes chain.exr | wc -w)" -eq "$levels" ] || fail "chain.exr: levels '$(mip_sizes chain.exr)'"
[ -f exr_levels/level1.exr ] || fail "--mip-dir of an .exr input should write .exr levels: $(ls exr_levels)"

# --level 1: one level on its own. A stitched level stays as it is; an
# unstitched one (level 1 of the painted chain, downsampled by hand) becomes
# seamless, and equals level 1 of the chain when that was made from it.
run stitch atlas/atlas.ism mips/level1.png --level 1 -o again1.png
[ "$RC" -eq 0 ] || fail "stitch --level 1: $(cat err.txt)"
same_image again1.png mips/level1.png || fail "stitching the stitched level 1 again changed it"
oiiotool painted.png --resize "${w1}x${h1}" -d uint8 -o painted1.png || fail "oiiotool --resize"
run check atlas/atlas.obj painted1.png
grep -Eq '^max error +0 ' out.txt && fail "random level 1 already seamless? $(cat out.txt)"
run stitch atlas/atlas.ism painted1.png --level 1 -o stitched1.png --device cpu
[ "$RC" -eq 0 ] || fail "stitch --level 1: $(cat err.txt)"
run check atlas/atlas.obj stitched1.png --samples 64 --max-error 2e-6
[ "$RC" -eq 0 ] || fail "--level 1 did not make level 1 seamless: $(cat out.txt err.txt)"

# Bad values. Usage errors first: exit 2, nothing written.
mkdir out
expect_usage() { # WORD ARGS...
    expect_failure "$@"
    [ "$RC" -eq 2 ] || fail "iseam ${*:2}: a usage error exits 2, got $RC"
}
expect_usage "--level must be in [0, 16]" stitch atlas/atlas.ism painted.png -o out/x.png --level 17
expect_usage "--level expects a non-negative integer, got 'one'" stitch atlas/atlas.ism painted.png -o out/x.png \
    --level one
expect_usage "--level stitches one level and --mip the chain" stitch atlas/atlas.ism painted.png -o out/x.tx --mip \
    --level 1
expect_usage "--level stitches one level and --mip the chain" stitch atlas/atlas.ism painted.png --mip-dir out/d \
    --level 0
expect_usage "--region re-stitches one level" stitch atlas/atlas.ism painted.png -o out/x.tx --mip --region 0,0,1,1
expect_usage "--mip-count must be in [1, 32]" stitch atlas/atlas.ism painted.png -o out/x.tx --mip --mip-count 0
expect_usage "--mip-count sets the levels of --mip or --mip-dir" stitch atlas/atlas.ism painted.png -o out/x.png \
    --mip-count 2
expect_usage "missing -o OUT (a .tx, .tif or .exr) or --mip-dir DIR" stitch atlas/atlas.ism painted.png --mip
expect_usage "--mip-levels must be in [1, 17]" build grid.obj -o out/b --mip-levels 0
expect_usage "--mip-levels must be in [1, 17]" build grid.obj -o out/b --mip-levels 18
expect_empty_dir out
# Errors the user can act on: exit 1, nothing written.
expect_failure "has 2 seamless levels (0 to 1); build the atlas with --mip-levels 3" stitch atlas/atlas.ism \
    painted.png -o out/x.png --level 2
expect_failure "but level 1 of the stitch map is ${w1}x${h1}" stitch atlas/atlas.ism painted.png -o out/x.png --level 1
expect_failure "--mip-count 9: a ${w}x${h} image has $levels MIP levels" stitch atlas/atlas.ism painted.png \
    -o out/x.tx --mip --mip-count 9
expect_failure "one PNG per level is the other way (iseam stitch --mip-dir)" stitch atlas/atlas.ism painted.png \
    -o out/x.png --mip
expect_failure "OpenEXR MIP map holds every level down to 1x1" stitch atlas/atlas.ism painted.exr -o out/x.exr --mip \
    --mip-count 2
expect_failure "cannot hold uint8 pixels exactly" stitch atlas/atlas.ism painted.png -o out/x.exr --mip
expect_failure "but level 0 of the stitch map is ${w}x${h}" stitch atlas/atlas.ism painted1.png --mip-dir out/d
expect_empty_dir out
# --mip-dir that cannot be made, and -o failing after the levels of
# --mip-dir were written: nothing left, not even the directories made.
touch out/file
expect_failure "out/file: exists and is not a directory" stitch atlas/atlas.ism painted.png --mip-dir out/file/d
expect_failure "cannot hold uint8 pixels exactly" stitch atlas/atlas.ism painted.png --mip-dir out/new/levels \
    -o out/x.exr
[ ! -e out/new ] || fail "a failed -o left the levels of --mip-dir behind: $(ls -R out/new)"
expect_failure "one PNG per level is the other way" stitch atlas/atlas.ism painted.png --mip-dir out/new/levels \
    -o out/x.png
[ ! -e out/new ] || fail "a failed -o left the levels of --mip-dir behind: $(ls -R out/new)"
rm out/file
expect_empty_dir out
# build: sizes that do not halve (the automatic scale is a multiple by itself).
expect_failure "scale 6 is not a multiple of 4" build grid.obj -o out/b --mip-levels 3 --scale 6
expect_failure "is not a multiple of 4" build grid.obj -o out/b --mip-levels 3 --size 30x32
expect_empty_dir out
echo "PASS: stitch_mip"
