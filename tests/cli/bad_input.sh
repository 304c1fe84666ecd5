# One bad input per run: bad_input.sh ISEAM CASE. Checks that iseam fails with
# a non-zero status below 128 (no crash), names the problem on stderr, and
# leaves nothing in the -o directory. Fixtures are written here, inline.
. "$(dirname "$0")/common.sh"
CASE=${2:?usage: bad_input.sh ISEAM CASE}

# A built atlas of the valid grid, for the stitch-map and image cases.
build_valid_atlas() {
    write_grid_obj grid.obj
    run build grid.obj -o atlas --scale 2 --quiet
    [ "$RC" -eq 0 ] || fail "cannot build the valid grid: $(cat err.txt)"
}

case $CASE in
missing_file)
    expect_build_failure "No such file" does_not_exist.obj
    ;;
garbage_file)
    # Binary bytes under an .obj name (a directory or chmod 000 do not stop root).
    printf 'v 0 0 0\n\001\002\003\377\376garbage\000\000\nf 1 2 3\n' >garbage.obj
    expect_build_failure "garbage.obj:2: binary data" garbage.obj
    ;;
truncated_mesh)
    # Cut inside the last face: "f 11/33 12/34 16/35 15/" on line 61.
    write_grid_obj grid.obj
    head -c $(($(wc -c <grid.obj) - 3)) grid.obj >cut.obj
    expect_build_failure "cut.obj:61:" cut.obj
    # Cut inside a vertex ("v 0 3" on line 13).
    head -c 100 grid.obj >cut_vertex.obj
    expect_build_failure "cut_vertex.obj:13:" cut_vertex.obj
    # Cut after the vertices: no face left.
    head -n 16 grid.obj >cut_faces.obj
    expect_build_failure "no faces" cut_faces.obj
    ;;
no_uvs)
    # A UV-less mesh that is not all quads is split into quads and builds; the
    # commands that need UVs on their input still refuse it.
    printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n' >tri.obj
    run build tri.obj -o tri_atlas
    [ "$RC" -eq 0 ] || fail "build of a UV-less triangle mesh: $(cat err.txt)"
    grep -q "6 facets (the input split into quads" out.txt || fail "no quad split in the summary: $(cat out.txt)"
    grep -q '"quad_split": true' tri_atlas/report.json || fail "report.json lacks quad_split: true"
    printf 'P6\n1 1\n255\n\001\002\003' >in.ppm
    expect_failure "no UVs" render tri.obj in.ppm -o render.png
    ;;
malformed_ply)
    # Found by tests/fuzz (fuzz_mesh_read): a mangled PLY header on which
    # OpenMesh's reader crashed; PLY now has its own reader. The regression
    # input's first byte is the harness's format choice, not part of the file.
    tail -c +2 "$(dirname "$0")/../fuzz/regressions/mesh_read/openmesh_ply_header_segv" >bad.ply
    expect_build_failure "bad.ply" bad.ply
    ;;
nan_position)
    printf 'v 0 0 0\nv 1 0 0\nv 0 nan 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n' >nan.obj
    expect_build_failure "nan.obj:3: vertex position is NaN or Inf" nan.obj
    ;;
inf_uv)
    printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 -inf\nf 1/1 2/2 3/3\n' >inf.obj
    expect_build_failure "inf.obj:6: texture coordinate is NaN or Inf" inf.obj
    ;;
non_manifold_edge)
    # Three triangles on the edge (1, 2), read by the OBJ reader.
    cat >nm.obj <<'OBJ'
v 0 0 0
v 1 0 0
v 0 1 0
v 0 -1 0
v 0 0 1
vt 0 0
vt 1 0
vt 0 1
f 1/1 2/2 3/3
f 2/2 1/1 4/3
f 1/1 2/2 5/3
OBJ
    expect_build_failure "non-manifold" nm.obj
    ;;
non_manifold_off)
    # The same through OpenMesh (OFF), which would silently duplicate vertices.
    cat >nm.off <<'END_OFF'
OFF
5 3 0
0 0 0
1 0 0
0 1 0
0 -1 0
0 0 1
3 0 1 2
3 1 0 3
3 0 1 4
END_OFF
    expect_build_failure "non-manifold" nm.off
    grep -qF "5 vertices and 3 faces" err.txt || fail "the message does not name the counts: $(cat err.txt)"
    ;;
not_grid_preserving)
    # The shared edge (2, 3) has UVs (1,0)-(0,1) on one side and the same
    # shifted by 0.3 on the other: no quarter turn + integer shift maps them.
    cat >ngpp.obj <<'OBJ'
v 0 0 0
v 1 0 0
v 0 1 0
v 1 1 0
vt 0 0
vt 1 0
vt 0 1
vt 1.3 0
vt 1.3 1
vt 0.3 1
f 1/1 2/2 3/3
f 2/4 4/5 3/6
OBJ
    expect_build_failure "edge" ngpp.obj
    grep -qF "residual" err.txt || fail "the message does not give the residual: $(cat err.txt)"
    ;;
scale_zero)
    write_grid_obj grid.obj
    expect_build_failure "--scale must be in [1, 4096]" grid.obj --scale 0
    [ "$RC" -eq 2 ] || fail "--scale 0 is a usage error (exit 2), got $RC"
    ;;
atlas_too_large)
    write_grid_obj grid.obj
    # An explicit scale is kept; the automatic one shrinks to fit (k = 1
    # gives a 4x4 atlas for the 3x3 grid), so it must be explicit here.
    expect_build_failure "maximum size" grid.obj --scale 2 --max-size 4
    ;;
option_limits)
    # The header's limits on options, refused by the tool as usage errors.
    write_grid_obj grid.obj
    expect_quick_failure "--scale must be in [1, 4096]" build grid.obj -o out --scale 4097
    expect_quick_failure "--max-size must be in [1, 65536]" build grid.obj -o out --max-size 65537
    expect_quick_failure "--size expects WxH with W, H in [1, 65536]" build grid.obj -o out --size 70000x16
    [ "$RC" -eq 2 ] || fail "an option over its limit is a usage error (exit 2), got $RC"
    [ ! -e out ] || fail "out was left behind"
    ;;
scale_beyond_max_size)
    # Issue 14: a scale whose texels the largest atlas cannot hold (here 150
    # million texels for a 64 x 64 atlas; the 96-facet cube-sphere took over
    # 13 GB before this check) fails before any per-texel work.
    write_grid_obj grid.obj
    expect_quick_failure "needs at least 150994944 atlas texels" build grid.obj -o out --scale 4096 --max-size 64
    [ ! -e out ] || fail "out was left behind"
    ;;
memory_budget)
    # The up-front memory estimate against --max-memory: an explicit scale
    # that needs more fails naming the figure; an automatic one is lowered.
    write_grid_obj grid.obj
    expect_quick_failure "more than the memory budget of 2.00 MiB" build grid.obj -o out --scale 1024 --max-size 65536 \
        --max-memory 2M
    grep -qE "scale 1024 needs about [0-9]+ MiB of memory" err.txt || fail "no figure in: $(cat err.txt)"
    [ ! -e out ] || fail "out was left behind"
    run build grid.obj -o auto --max-memory 1M --quiet
    [ "$RC" -eq 0 ] || fail "an automatic scale under a 1 MiB budget: $(cat err.txt)"
    expect_quick_failure "even at scale 1" build grid.obj -o out --max-memory 1K
    expect_failure "--max-memory expects a size" build grid.obj -o out --max-memory 12Q
    [ "$RC" -eq 2 ] || fail "a bad --max-memory is a usage error (exit 2), got $RC"
    ;;
allocation_failure)
    # Allocations that fail although the estimate fit the budget (a small
    # address-space limit, budget off): "out of memory" naming the stage and
    # exit status 1, never an abort, at every limit tried. A limit under which
    # the process cannot even load its shared libraries (iseam --version
    # fails: one of them aborts in its initialiser) is skipped; at least one
    # limit must make the build itself run out. ulimit -v and the sanitizers'
    # shadow memory exclude each other: skipped there.
    [ "${ISEAM_TEST_SANITIZED:-0}" = "1" ] && skip "address-space limits do not work under the sanitizers"
    write_grid_obj grid.obj
    ran_out=0
    for limit_mb in 400 500 600 700 800 1000 1200; do
        (ulimit -v $((limit_mb * 1024)) && "$ISEAM" --version) >/dev/null 2>&1 || continue
        rm -rf out
        ISEAM_WRAP="prlimit --as=$((limit_mb * 1048576))"
        run build grid.obj -o out --scale 4096 --max-size 65536 --max-memory none --quiet
        ISEAM_WRAP=
        [ "$RC" -lt 128 ] || fail "under a $limit_mb MB limit the build crashed (exit $RC): $(cat err.txt)"
        if [ "$RC" -ne 0 ]; then
            [ "$RC" -eq 1 ] || fail "under a $limit_mb MB limit: exit $RC, expected 1: $(cat err.txt)"
            grep -qE "out of memory in the '[a-z ]+' stage" err.txt || fail "under $limit_mb MB: $(cat err.txt)"
            [ ! -e out ] || fail "out was left behind"
            ran_out=$((ran_out + 1))
            echo "ok: $limit_mb MB: $(cat err.txt)"
        fi
    done
    [ "$ran_out" -gt 0 ] || fail "no limit made the build run out of memory"
    ;;
huge_polygon)
    # One polygon of 70,000 corners (it took 42 s before the limit).
    awk 'BEGIN { n = 70000; for (i = 0; i < n; ++i) printf "v %.9f %.9f 0\n", cos(6.283185307 * i / n), sin(6.283185307 * i / n);
                 printf "f"; for (i = 1; i <= n; ++i) printf " %d", i; printf "\n" }' >polygon.obj
    expect_quick_failure "facet 0 has 70000 corners; at most 1024 are accepted" build polygon.obj -o out
    [ ! -e out ] || fail "out was left behind"
    ;;
levels_missing_file)
    # Adaptive resolution (--levels FILE, one level per input facet): the file
    # is read before the mesh; nothing is written when it is refused.
    write_grid_obj grid.obj
    expect_build_failure "nope.txt: cannot open the levels file" grid.obj --levels nope.txt
    ;;
levels_not_integer)
    write_grid_obj grid.obj
    printf '0 1 0\n1 1.5 0\n0 0 0\n' >levels.txt
    expect_build_failure "levels.txt:2: entry 5 (facet 4): '1.5' is not an integer" grid.obj --levels levels.txt
    printf '0 1 0\n1 0 0\n0 0 two\n' >levels.txt
    expect_build_failure "levels.txt:3: entry 9 (facet 8): 'two' is not an integer" grid.obj --levels levels.txt
    ;;
levels_negative)
    write_grid_obj grid.obj
    printf '0 0 0 0\n0 0 -1 0 0\n' >levels.txt
    expect_build_failure "levels.txt:2: entry 7 (facet 6): level -1 is negative" grid.obj --levels levels.txt
    ;;
levels_above_max_level)
    # Above --max-level (default 8, the header's ISEAM_MAX_FACET_LEVEL) and
    # above a lower --max-level; a huge number is above too, not wrapped.
    write_grid_obj grid.obj
    printf '0 0 0 0 9 0 0 0 0\n' >levels.txt
    expect_build_failure "levels.txt:1: entry 5 (facet 4): level 9 is above --max-level 8" grid.obj --levels levels.txt
    printf '0 0 0 0 2 0 0 0 0\n' >levels.txt
    expect_build_failure "levels.txt:1: entry 5 (facet 4): level 2 is above --max-level 1" grid.obj --levels levels.txt \
        --max-level 1
    printf '0 0 0\n\n\n0 0 0 0 0 18446744073709551617\n' >levels.txt
    expect_build_failure "levels.txt:4: entry 9 (facet 8): level 18446744073709551617 is above --max-level 8" grid.obj \
        --levels levels.txt
    ;;
levels_too_few)
    write_grid_obj grid.obj
    printf '0 1 2\n0 1 2\n0 1\n' >levels.txt
    expect_build_failure "levels.txt: too few entries: 8 (the last on line 3), the mesh has 9 facets" grid.obj \
        --levels levels.txt
    : >empty.txt
    expect_build_failure "empty.txt: too few entries: 0" grid.obj --levels empty.txt
    ;;
levels_too_many)
    write_grid_obj grid.obj
    printf '0 1 2\n0 1 2\n0 1 2\n1\n' >levels.txt
    expect_build_failure "levels.txt:4: 10 entries, one too many from entry 10 on: the mesh has 9 facets" grid.obj \
        --levels levels.txt
    ;;
levels_split_quads_disagree)
    # A UV-less mesh with triangles is split into a quad per corner; a file of
    # one level per quad (facet_levels.txt of such a build) must give the
    # quads of one input facet the same level.
    printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n' >tri.obj
    printf '1 1 1\n0 2 0\n' >levels.txt
    expect_build_failure "levels.txt: entries 4 to 6 (the quads of facet 1" tri.obj --levels levels.txt
    ;;
levels_and_texel_density)
    write_grid_obj grid.obj
    printf '0 0 0 0 0 0 0 0 0\n' >levels.txt
    expect_build_failure "--levels and --texel-density are alternatives" grid.obj --levels levels.txt \
        --texel-density auto
    [ "$RC" -eq 2 ] || fail "--levels with --texel-density is a usage error (exit 2), got $RC"
    ;;
texel_density_invalid)
    write_grid_obj grid.obj
    for d in 0 -1 -0.5 nan inf -inf 1e999 abc 2x ''; do
        expect_build_failure "--texel-density expects a number > 0 (texels per world unit) or 'auto', got '$d'" \
            grid.obj --texel-density "$d"
        [ "$RC" -eq 2 ] || fail "--texel-density '$d' is a usage error (exit 2), got $RC"
    done
    ;;
max_level_out_of_range)
    write_grid_obj grid.obj
    expect_build_failure "--max-level must be in [0, 8]" grid.obj --max-level 9
    [ "$RC" -eq 2 ] || fail "--max-level 9 is a usage error (exit 2), got $RC"
    expect_build_failure "--max-level expects a non-negative integer, got '-1'" grid.obj --max-level -1
    ;;
write_failure_rolls_back)
    # atlas.obj is written, then atlas.ism cannot replace a directory of that
    # name: atlas.obj must be removed again, the directory left as it was.
    write_grid_obj grid.obj
    mkdir -p out/atlas.ism
    expect_failure "atlas.ism" build grid.obj -o out --quiet
    [ "$(ls -A out)" = "atlas.ism" ] || fail "out holds $(ls -A out | tr '\n' ' ') after a failed write"
    [ -d out/atlas.ism ] && [ -z "$(ls -A out/atlas.ism)" ] || fail "out/atlas.ism was changed"
    ;;
levels_write_failure_rolls_back)
    # facet_levels.txt is written last: when it cannot replace a directory of
    # that name, atlas.obj, atlas.ism and report.json are removed again.
    write_grid_obj grid.obj
    printf '0 1 0 1 2 1 0 1 0\n' >levels.txt
    mkdir -p out/facet_levels.txt
    expect_failure "facet_levels.txt" build grid.obj -o out --levels levels.txt --scale 2 --quiet
    [ "$(ls -A out)" = "facet_levels.txt" ] || fail "out holds $(ls -A out | tr '\n' ' ') after a failed write"
    [ -z "$(ls -A out/facet_levels.txt)" ] || fail "out/facet_levels.txt was changed"
    ;;
corrupted_stitch_map)
    build_valid_atlas
    size=$(wc -c <atlas/atlas.ism)
    off=$((size / 2))
    byte=$(od -An -tu1 -j "$off" -N1 atlas/atlas.ism | tr -d ' ')
    printf "\\$(printf '%03o' $((255 - byte)))" | dd of=atlas/atlas.ism bs=1 seek="$off" conv=notrunc 2>/dev/null
    printf 'P6\n1 1\n255\n\001\002\003' >in.ppm
    mkdir stitched
    expect_failure "stitch map" stitch atlas/atlas.ism in.ppm -o stitched/out.png
    expect_empty_dir stitched
    ;;
truncated_stitch_map)
    build_valid_atlas
    head -c $(($(wc -c <atlas/atlas.ism) / 2)) atlas/atlas.ism >cut.ism
    printf 'P6\n1 1\n255\n\001\002\003' >in.ppm
    mkdir stitched
    expect_failure "truncated" stitch cut.ism in.ppm -o stitched/out.png
    expect_empty_dir stitched
    ;;
stitch_map_limits)
    # Maps over the header's limits (ISEAM_MAX_STITCH_LEVELS, ISEAM_MAX_ROW_TERMS,
    # ISEAM_MAX_ATLAS_SIDE), written with a valid checksum so that the
    # validator, not the checksum, refuses them (format: lib/map/stitch_map.cpp).
    command -v python3 >/dev/null 2>&1 || skip "python3 is not installed"
    python3 - <<'PY' || fail "could not write the maps"
import struct
def fnv(b):
    h = 1469598103934665603
    for x in b:
        h = ((h ^ x) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h
def save(name, width, height, levels):  # levels: [[(dst, offsets, src, weights), ...], ...]
    out = b"ISEAMSM\0" + struct.pack("<5I", 1, 1, width, height, len(levels))
    for l, waves in enumerate(levels):
        out += struct.pack("<3I", max(1, width >> l), max(1, height >> l), len(waves))
        for dst, offsets, src, weights in waves:
            out += struct.pack("<2I", len(dst), len(src))
            out += struct.pack("<%dI" % len(dst), *dst) + struct.pack("<%dI" % len(offsets), *offsets)
            out += struct.pack("<%dI" % len(src), *src) + struct.pack("<%df" % len(weights), *weights)
    open(name, "wb").write(out + struct.pack("<Q", fnv(out)))
save("levels.ism", 4, 4, [[] for _ in range(18)])
save("terms.ism", 32, 32, [[([0], [0, 257], list(range(1, 258)), [1 / 512] * 257)]])
save("side.ism", 65537, 1, [[]])
save("ok.ism", 32, 32, [[([0], [0, 256], list(range(1, 257)), [1 / 512] * 256)]])
PY
    { printf 'P6\n32 32\n255\n'; head -c $((32 * 32 * 3)) /dev/zero; } >in.ppm
    mkdir stitched
    expect_quick_failure "stitch map: 18 levels (1 to 17 are accepted)" stitch levels.ism in.ppm -o stitched/out.png
    expect_quick_failure "row 0 has 257 terms, at most 256 are accepted" stitch terms.ism in.ppm -o stitched/out.png
    expect_quick_failure "atlas size 65537x1 out of range" stitch side.ism in.ppm -o stitched/out.png
    expect_empty_dir stitched
    run stitch ok.ism in.ppm -o stitched/out.png
    [ "$RC" -eq 0 ] || fail "a map at the term limit was refused: $(cat err.txt)"
    ;;
wrong_image_size)
    build_valid_atlas
    w=$(json_int width atlas/report.json)
    h=$(json_int height atlas/report.json)
    [ -n "$w" ] && [ -n "$h" ] || fail "no width/height in report.json"
    # One column too many.
    { printf 'P6\n%d %d\n255\n' $((w + 1)) "$h"; head -c $(((w + 1) * h * 3)) /dev/zero; } >wide.ppm
    mkdir stitched
    expect_failure "but level 0 of the stitch map is ${w}x${h}" stitch atlas/atlas.ism wide.ppm -o stitched/out.png
    expect_empty_dir stitched
    ;;
*)
    fail "unknown case '$CASE'"
    ;;
esac
echo "PASS: $CASE"
