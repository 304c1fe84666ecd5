# Help texts list every command and flag; usage errors exit 2, not 1.
. "$(dirname "$0")/common.sh"

run --help
[ "$RC" -eq 0 ] || fail "iseam --help exits $RC"
for cmd in build stitch check export transfer; do grep -q "^  $cmd " out.txt || fail "iseam --help does not list $cmd"; done

expect_flags() {
    local cmd=$1
    shift
    run "$cmd" --help
    [ "$RC" -eq 0 ] || fail "iseam $cmd --help exits $RC"
    for flag in "$@"; do grep -qF -- "$flag" out.txt || fail "iseam $cmd --help does not explain $flag"; done
}
expect_flags build -o --filter --scale --max-size --no-coalesce --mip-levels --levels --texel-density --max-level \
    facet_levels.txt --quiet
expect_flags stitch -o --srgb --device --region --level --mip --mip-dir --mip-count
expect_flags check --filter --samples --seed --max-error
expect_flags export -o --output
expect_flags transfer -o --output --srgb --no-stitch

run
[ "$RC" -eq 2 ] || fail "iseam without arguments exits $RC, expected 2"
expect_failure "unknown command 'frobnicate'" frobnicate
[ "$RC" -eq 2 ] || fail "unknown command exits $RC, expected 2"
expect_failure "unknown option '--bogus'" build m.obj -o out --bogus
[ "$RC" -eq 2 ] || fail "unknown option exits $RC, expected 2"
expect_failure "missing -o DIR" build m.obj
[ "$RC" -eq 2 ] || fail "missing -o exits $RC, expected 2"
expect_failure "unknown filter 'linear'" build m.obj -o out --filter linear
[ "$RC" -eq 2 ] || fail "bad --filter exits $RC, expected 2"
expect_failure "--samples must be >= 1" check m.obj i.png --samples 0
expect_failure "--max-error expects a number" check m.obj i.png --max-error -1
[ ! -e out ] || fail "a usage error created the output directory"
echo "PASS: usage"
