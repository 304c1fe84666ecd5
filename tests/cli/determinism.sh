# The build is a pure function (DESIGN §1): the same mesh and options give
# byte-identical atlas.obj and atlas.ism, and the same report apart from its
# wall-clock "seconds" entry.
. "$(dirname "$0")/common.sh"

write_grid_obj grid.obj
for dir in a b; do
    run build grid.obj -o "$dir" --quiet
    [ "$RC" -eq 0 ] || fail "build into $dir: $(cat err.txt)"
done
for f in atlas.obj atlas.ism; do
    cmp a/$f b/$f || fail "$f differs between two identical builds"
done
sed '/"seconds"/d' a/report.json >a.json
sed '/"seconds"/d' b/report.json >b.json
[ "$(wc -l <a.json)" -gt 5 ] || fail "report.json is almost empty"
cmp a.json b.json || fail "report.json differs between two identical builds (beyond timings)"
echo "PASS: determinism"
