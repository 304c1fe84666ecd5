# Adaptive resolution from the command line (iseam build --levels FILE,
# --texel-density D, DESIGN §4.5) end to end: a generated 12 x 12 patch whose
# quads have their own quarter turn and shift of the grid (every interior
# edge a seam) and grow in size across the patch, with levels 0-2 drawn
# from a fixed-seed generator. The build summary shows the levels;
# DIR/facet_levels.txt lists them in --levels' format, and rebuilding from
# it gives byte-identical outputs; random texels, stitched, pass
# `iseam check`. Allowed errors: nearest 0 (copies only); bilinear and
# bicubic on float texels 2e-6 (as in stitch_roundtrip.sh: atlas.obj holds
# float32 vt), on uint8 texels half an 8-bit step more: where levels meet, the
# finer side's texels are weighted rows (interpolations of the coarser side),
# rounded to the nearest 8-bit value.
. "$(dirname "$0")/common.sh"

# write_patch_obj PATH N: an N x N patch on a bent surface, quad widths
# growing by 1.15 a column (so the 3D size of a grid cell varies for
# --texel-density), each quad's UVs the cell (i, j) turned by its own
# quarter turn and shifted by its own integer vector.
write_patch_obj() {
    awk -v n="$2" 'BEGIN {
        x = 0
        for (i = 0; i <= n; ++i) { xs[i] = x; x += 1.15 ^ i }
        for (j = 0; j <= n; ++j)
            for (i = 0; i <= n; ++i)
                printf "v %.17g %.17g %.17g\n", xs[i], j, 0.05 * xs[i] * xs[i] / n
        for (j = 0; j < n; ++j)
            for (i = 0; i < n; ++i) {
                f = j * n + i
                r = (f * 7 + 3) % 4; su = (f * 5) % 11 - 5; sv = (f * 3) % 7 - 3
                cu[0] = i; cv[0] = j; cu[1] = i + 1; cv[1] = j
                cu[2] = i + 1; cv[2] = j + 1; cu[3] = i; cv[3] = j + 1
                for (c = 0; c < 4; ++c) {
                    u = cu[c]; v = cv[c]
                    for (t = 0; t < r; ++t) { w = -v; v = u; u = w }
                    printf "vt %d %d\n", u + su, v + sv
                }
            }
        for (j = 0; j < n; ++j)
            for (i = 0; i < n; ++i) {
                f = j * n + i; a = j * (n + 1) + i + 1
                printf "f %d/%d %d/%d %d/%d %d/%d\n", a, 4*f+1, a+1, 4*f+2, a+n+2, 4*f+3, a+n+1, 4*f+4
            }
    }' >"$1"
}

# write_levels PATH COUNT SEED: COUNT levels in 0..2 from a Park-Miller
# stream (exact in awk's doubles), 16 to a line.
write_levels() {
    awk -v n="$2" -v s="$3" 'BEGIN {
        for (k = 0; k < n; ++k) {
            s = (s * 16807) % 2147483647
            printf "%d%s", s % 3, (k % 16 == 15 || k == n - 1) ? "\n" : " "
        }
    }' >"$1"
}

# The levels of a file, one per line (for comparing files of either layout).
one_per_line() { tr -s ' \t\r' '\n' <"$1" | sed '/^$/d'; }

write_patch_obj patch.obj 12
write_levels levels.txt 144 20240611
for l in 0 1 2; do
    [ "$(one_per_line levels.txt | grep -cx "$l")" -gt 10 ] || fail "the generated levels lack level $l"
done

for filter in nearest bilinear bicubic; do
    run build patch.obj -o "$filter" --filter "$filter" --levels levels.txt
    [ "$RC" -eq 0 ] || fail "build --levels ($filter): $(cat err.txt)"
    cat out.txt
    want="facet levels (facets per level): 0: $(one_per_line levels.txt | grep -cx 0), 1: $(one_per_line levels.txt | grep -cx 1), 2: $(one_per_line levels.txt | grep -cx 2)"
    grep -qxF "$want" out.txt || fail "the summary does not say '$want': $(cat out.txt)"
    grep -Eq '^[0-9]+ required texels, [0-9]+ stitch rows \([0-9]+ weighted, [0-9]+ terms\), [0-9]+ waves?$' out.txt ||
        fail "no weighted rows in the summary: $(cat out.txt)"
    if [ "$filter" != nearest ]; then
        grep -Eq 'stitch rows \([1-9][0-9]* weighted' out.txt || fail "no weighted rows for $filter: $(cat out.txt)"
    fi
    grep -qF "$filter/facet_levels.txt" out.txt || fail "facet_levels.txt is not among the files written"
    [ "$(wc -l <"$filter/facet_levels.txt")" -eq 144 ] || fail "$filter/facet_levels.txt has not 144 lines"
    one_per_line levels.txt | cmp -s - "$filter/facet_levels.txt" || fail "$filter/facet_levels.txt is not the levels given"

    # Rebuilt from facet_levels.txt: the same bytes.
    run build patch.obj -o "$filter-again" --filter "$filter" --levels "$filter/facet_levels.txt" --quiet
    [ "$RC" -eq 0 ] || fail "rebuild from $filter/facet_levels.txt: $(cat err.txt)"
    for f in atlas.ism atlas.obj facet_levels.txt; do
        cmp "$filter/$f" "$filter-again/$f" || fail "$f differs after a rebuild from facet_levels.txt ($filter)"
    done

    # Random texels: seams visible before stitching, invisible after.
    w=$(json_int width "$filter/report.json")
    h=$(json_int height "$filter/report.json")
    [ -n "$w" ] && [ -n "$h" ] || fail "no width/height in $filter/report.json"
    write_random_image "$filter/painted.png" "$w" "$h"
    oiiotool --pattern noise:type=uniform:min=0:max=1:seed=7 "${w}x$h" 4 -d float -o "$filter/painted.exr" ||
        fail "oiiotool could not make $filter/painted.exr"
    case $filter in
    nearest) images="png:0 exr:0" ;;
    *) images="png:0.0019628 exr:2e-6" ;; # 0.5/255 + 2e-6
    esac
    for image in $images; do
        ext=${image%%:*}
        allowed=${image#*:}
        run check "$filter/atlas.obj" "$filter/painted.$ext" --filter "$filter"
        [ "$RC" -eq 0 ] || fail "check of the painted image: $(cat err.txt)"
        grep -Eq '^max error +0 ' out.txt && fail "random texels already seamless? $(cat out.txt)"
        run stitch "$filter/atlas.ism" "$filter/painted.$ext" -o "$filter/stitched.$ext"
        [ "$RC" -eq 0 ] || fail "stitch ($filter, .$ext): $(cat err.txt)"
        run check "$filter/atlas.obj" "$filter/stitched.$ext" --filter "$filter" --samples 64 --max-error "$allowed"
        echo "$filter, .$ext: $(grep '^max error' out.txt)"
        [ "$RC" -eq 0 ] || fail "$filter, .$ext: seams still visible after stitching the adaptive atlas: $(cat out.txt err.txt)"
    done
done

# Every level 0 given: the atlas of a plain build (facet_levels.txt beside it).
write_levels zeros.txt 144 1
sed 's/[0-9]/0/g' zeros.txt >zeros0.txt
run build patch.obj -o plain --quiet
[ "$RC" -eq 0 ] || fail "plain build: $(cat err.txt)"
[ ! -e plain/facet_levels.txt ] || fail "a build without levels wrote facet_levels.txt"
run build patch.obj -o zeros --levels zeros0.txt
[ "$RC" -eq 0 ] || fail "build with all levels 0: $(cat err.txt)"
grep -q "facet levels" out.txt && fail "the summary shows levels although all are 0: $(cat out.txt)"
cmp plain/atlas.ism zeros/atlas.ism || fail "levels all 0 do not give the plain build's stitch map"
[ -e zeros/facet_levels.txt ] || fail "--levels did not write facet_levels.txt"

# --texel-density: levels from the surface, written out; rebuilt from the file
# at the scale the density build chose, the same stitch map.
run build patch.obj -o density --texel-density auto --max-level 3
[ "$RC" -eq 0 ] || fail "build --texel-density auto: $(cat err.txt)"
cat out.txt
grep -q "^facet levels (facets per level): 0: " out.txt || fail "no levels from --texel-density auto: $(cat out.txt)"
one_per_line density/facet_levels.txt | grep -qvx '[0-3]' && fail "a density level above --max-level 3"
k=$(json_int scale density/report.json)
run build patch.obj -o density-again --levels density/facet_levels.txt --scale "$k" --quiet
[ "$RC" -eq 0 ] || fail "rebuild from density/facet_levels.txt: $(cat err.txt)"
cmp density/atlas.ism density-again/atlas.ism || fail "atlas.ism differs after a rebuild from the density's levels"

# A UV-less mesh with triangles is split into a quad per corner: levels per
# input facet; facet_levels.txt lists the quads and rebuilds the same atlas.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 0.5 0\nf 1 2 3\nf 2 4 3\nf 2 5 4\n' >tri.obj
printf '0 2 1\n' >tri_levels.txt
run build tri.obj -o tri --levels tri_levels.txt --scale 4
[ "$RC" -eq 0 ] || fail "build of the split triangles with --levels: $(cat err.txt)"
[ "$(one_per_line tri/facet_levels.txt | tr '\n' ' ')" = "0 0 0 2 2 2 1 1 1 " ] ||
    fail "tri/facet_levels.txt is not a level per quad: $(tr '\n' ' ' <tri/facet_levels.txt)"
run build tri.obj -o tri-again --levels tri/facet_levels.txt --scale 4 --quiet
[ "$RC" -eq 0 ] || fail "rebuild from tri/facet_levels.txt: $(cat err.txt)"
cmp tri/atlas.ism tri-again/atlas.ism || fail "the split mesh's atlas.ism differs after a rebuild from facet_levels.txt"
echo "PASS: levels"
