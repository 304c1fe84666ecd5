# Shared helpers and fixtures of the CLI tests (sourced; $1 is the iseam binary).
# Every test works in its own temporary directory, removed on exit.
set -u

ISEAM=${1:?usage: test.sh PATH_TO_ISEAM ...}
case $ISEAM in /*) ;; *) ISEAM=$PWD/$ISEAM ;; esac
[ -x "$ISEAM" ] || { echo "FAIL: $ISEAM is not executable" >&2; exit 1; }
WORK=$(mktemp -d "${TMPDIR:-/tmp}/iseam-cli.XXXXXX") || exit 1
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1

fail() {
    echo "FAIL: $*" >&2
    exit 1
}

skip() {
    echo "SKIP: $*" >&2
    exit 77
}

# run ARGS...: runs iseam, stdout in out.txt, stderr in err.txt, status in $RC.
# ISEAM_WRAP (a test's own) or else ISEAM_TEST_WRAP (scripts/test-valgrind:
# "valgrind -q ...") is a command put in front. A sanitizer or valgrind
# report fails the test whatever the exit status.
run() {
    # shellcheck disable=SC2086
    ${ISEAM_WRAP:-${ISEAM_TEST_WRAP:-}} "$ISEAM" "$@" >out.txt 2>err.txt
    RC=$?
    if grep -qE 'ERROR: (Address|Leak)Sanitizer|runtime error:|^==[0-9]+== ' err.txt; then
        fail "iseam $*: sanitizer or valgrind report: $(cat err.txt)"
    fi
}

# expect_failure WORD ARGS...: iseam must fail without crashing and say WORD
# (a fixed string) on stderr.
expect_failure() {
    local word=$1
    shift
    run "$@"
    [ "$RC" -ne 0 ] || fail "iseam $* succeeded; expected a failure mentioning '$word'"
    [ "$RC" -lt 128 ] || fail "iseam $* crashed (exit status $RC): $(cat err.txt)"
    grep -qF -- "$word" err.txt || fail "iseam $*: stderr does not mention '$word': $(cat err.txt)"
    echo "ok: iseam $* -> exit $RC: $(head -n 3 err.txt | tr '\n' ' ')"
}

# expect_quick_failure WORD ARGS...: expect_failure, and the failure takes
# under a second of CPU time (user + system: a loaded machine does not make
# it flaky) and under 100 MB more memory than `iseam --version` (which is
# mostly the shared libraries). Needs GNU time (/usr/bin/time); sanitizer
# builds (ISEAM_TEST_SLOW=1) get 10 s and 1 GB, their runtime being slower
# and larger.
expect_quick_failure() {
    local word=$1 max_s=1 max_kb=102400 base_kb peak_kb seconds
    shift
    [ "${ISEAM_TEST_SLOW:-0}" = "1" ] && max_s=10 max_kb=1048576
    if [ ! -x /usr/bin/time ] || [ -n "${ISEAM_TEST_WRAP:-}" ]; then
        echo "note: time and memory not checked (no /usr/bin/time, or under ISEAM_TEST_WRAP)"
        expect_failure "$word" "$@"
        return
    fi
    /usr/bin/time -f "%e %M" -o base.txt "$ISEAM" --version >/dev/null 2>&1
    base_kb=$(awk '{print $2}' base.txt)
    ISEAM_WRAP="/usr/bin/time -f %U_%S_%M -o usage.txt"
    expect_failure "$word" "$@"
    ISEAM_WRAP=
    seconds=$(tail -n 1 usage.txt | tr '_' ' ' | awk '{print $1 + $2}')
    peak_kb=$(tail -n 1 usage.txt | tr '_' ' ' | awk '{print $3}')
    awk -v s="$seconds" -v m="$max_s" 'BEGIN { exit !(s < m) }' ||
        fail "iseam $* took $seconds s of CPU time to fail (at most $max_s s)"
    [ $((peak_kb - base_kb)) -lt "$max_kb" ] ||
        fail "iseam $* used $((peak_kb - base_kb)) KB more than iseam --version (at most $max_kb KB)"
    echo "ok: failed in $seconds s of CPU time, $(((peak_kb - base_kb) / 1024)) MB over the process baseline"
}

# expect_empty_dir DIR: DIR exists and holds nothing (no output, no temporary file).
expect_empty_dir() {
    [ -d "$1" ] || fail "$1 was removed"
    [ -z "$(ls -A "$1")" ] || fail "$1 is not empty after a failure: $(ls -A "$1" | tr '\n' ' ')"
}

# expect_build_failure WORD MESH [OPTIONS...]: `iseam build MESH -o DIR` fails
# saying WORD, both into a DIR it would create (it must not be left behind) and
# into an existing empty DIR (it must stay empty).
expect_build_failure() {
    local word=$1 mesh=$2
    shift 2
    rm -rf new_out old_out
    expect_failure "$word" build "$mesh" -o new_out "$@"
    [ ! -e new_out ] || fail "build failed but left new_out behind: $(ls -A new_out | tr '\n' ' ')"
    mkdir old_out
    expect_failure "$word" build "$mesh" -o old_out "$@"
    expect_empty_dir old_out
}

# The number after `"KEY":` in a JSON file (integers only).
json_int() {
    sed -n "s/^.*\"$1\": *\([0-9][0-9]*\).*$/\1/p" "$2" | head -n 1
}

# A 3x3 grid of unit quads whose UVs are each quad's own quarter turn and
# integer shift of the grid cell: a valid GPP whose every interior edge is a
# seam with a non-trivial transition. Lines 1-16 v, 17-52 vt, 53-61 f.
write_grid_obj() {
    cat >"$1" <<'OBJ'
v 0 0 0
v 1 0 0
v 2 0 0
v 3 0 0
v 0 1 0
v 1 1 0
v 2 1 0
v 3 1 0
v 0 2 0
v 1 2 0
v 2 2 0
v 3 2 0
v 0 3 0
v 1 3 0
v 2 3 0
v 3 3 0
vt 1 5
vt 2 5
vt 2 6
vt 1 6
vt 4 6
vt 4 7
vt 3 7
vt 3 6
vt 5 5
vt 4 5
vt 4 4
vt 5 4
vt 1 2
vt 0 2
vt 0 1
vt 1 1
vt 5 2
vt 5 1
vt 6 1
vt 6 2
vt 9 4
vt 10 4
vt 10 5
vt 9 5
vt 1 3
vt 2 3
vt 2 4
vt 1 4
vt 2 2
vt 2 3
vt 1 3
vt 1 2
vt 5 -1
vt 4 -1
vt 4 -2
vt 5 -2
f 1/1 2/2 6/3 5/4
f 2/5 3/6 7/7 6/8
f 3/9 4/10 8/11 7/12
f 5/13 6/14 10/15 9/16
f 6/17 7/18 11/19 10/20
f 7/21 8/22 12/23 11/24
f 9/25 10/26 14/27 13/28
f 10/29 11/30 15/31 14/32
f 11/33 12/34 16/35 15/36
OBJ
}

# write_random_image PATH W H: reproducible uniform RGBA noise, uint8, made by
# oiiotool (openimageio-tools); the test is skipped without it.
write_random_image() {
    command -v oiiotool >/dev/null 2>&1 || skip "oiiotool (openimageio-tools) is not installed"
    oiiotool --pattern noise:type=uniform:min=0:max=1:seed=7 "$2x$3" 4 -d uint8 -o "$1" ||
        fail "oiiotool could not make $1"
}
