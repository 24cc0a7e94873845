#!/usr/bin/env bash
# End-to-end test of tools/bench/same-beds.sh:
#   - the same binary as base and new gives the same beds (exit 0, every run "same");
#   - a "new" binary that packs a different bed (a wrapper adding an override that
#     changes the motion) is found out (exit 1, the run named DIFFERENT, its runs kept);
#   - a "new" binary that fails is reported as a failed run (exit 1);
#   - bad arguments fail with a message naming them (exit 2).
#
#   tests/bench/test-same-beds.sh VDBPACK
#
# About 30 s on 2 cores (the quick set once, then single demo runs).
set -uo pipefail

[ $# -ge 1 ] || { echo "usage: $0 VDBPACK" >&2; exit 2; }
[ -x "$1" ] || { echo "$0: '$1' is not an executable vdbpack" >&2; exit 2; }
vdbpack=$(realpath "$1")
root=$(cd "$(dirname "$0")/../.." && pwd)
script=$root/tools/bench/same-beds.sh
work=$(mktemp -d "${TMPDIR:-/tmp}/test-same-beds.XXXXXX")

failures=0
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}
pass() { echo "ok: $*"; }

# 1. The same binary twice: every bed of the quick set is the same.
bash "$script" --base "$vdbpack" --new "$vdbpack" --out "$work/same" >"$work/same.txt" 2>"$work/same.err"
rc=$?
if [ "$rc" = 0 ]; then pass "same binary: exit 0"; else fail "same binary: exit $rc ($(cat "$work/same.err"))"; fi
rows=$(grep -c '^| [a-z0-9-]* | [0-9.]* | [0-9.]* | same |$' "$work/same.txt")
if [ "$rows" = 7 ]; then pass "same binary: 7 runs, all the same"; else fail "same binary: $rows of 7 runs 'same':
$(cat "$work/same.txt")"; fi
for pair in ring:rings trilobe:trilobes quadrilobe:quadrilobes sphere:spheres mesh:meshes; do
    shape=${pair%%:*} bed=${pair#*:}
    if grep -q "shape = \"$shape\"" "$work/same/$bed.toml" 2>/dev/null &&
       grep -q "^shape = \"$shape\"" "$work/same/$bed-s"*-new/bed.toml 2>/dev/null; then
        pass "the $shape bed was made and packed"
    else
        fail "the $shape bed was not made from the demo, or not packed"
    fi
done

# 2. A binary that packs another bed: found out, named, runs kept.
cat >"$work/other.sh" <<EOF
#!/usr/bin/env bash
exec "$vdbpack" "\$@" packing.rebound_probability=0.3
EOF
chmod +x "$work/other.sh"
bash "$script" --base "$vdbpack" --new "$work/other.sh" --beds demo-s1-t1 --out "$work/other" \
    >"$work/other.txt" 2>"$work/other.err"
rc=$?
if [ "$rc" = 1 ]; then pass "different bed: exit 1"; else fail "different bed: exit $rc"; fi
if grep -q '^| demo-s1-t1 | [0-9.]* | [0-9.]* | DIFFERENT |$' "$work/other.txt"; then
    pass "different bed: the run is named DIFFERENT"
else
    fail "different bed: no DIFFERENT row: $(cat "$work/other.txt")"
fi
if [ "$(grep -c '^| [a-z0-9-]* | [0-9.]* |' "$work/other.txt")" = 1 ]; then pass "--beds ran only the named run"; else fail "--beds: $(cat "$work/other.txt")"; fi
if [ -f "$work/other/demo-s1-t1-new/pellets.csv" ] && grep -q "not the same beds" "$work/other.err"; then
    pass "different bed: runs kept and said so"
else
    fail "different bed: runs not kept, or not said: $(cat "$work/other.err")"
fi

# 3. A binary that fails.
printf '#!/usr/bin/env bash\necho "broken build" >&2\nexit 3\n' >"$work/broken.sh"
chmod +x "$work/broken.sh"
bash "$script" --base "$vdbpack" --new "$work/broken.sh" --beds demo-s1-t1 --out "$work/broken" \
    >"$work/broken.txt" 2>"$work/broken.err"
rc=$?
if [ "$rc" = 1 ] && grep -q '| run failed |' "$work/broken.txt" && grep -q "the new binary .* failed" "$work/broken.err"; then
    pass "failing binary: exit 1, the run reported failed"
else
    fail "failing binary: exit $rc: $(cat "$work/broken.txt" "$work/broken.err")"
fi

# 4. Bad arguments.
check_bad() { # expected-message args...
    local want=$1; shift
    local err
    err=$(bash "$script" "$@" 2>&1 >/dev/null)
    local rc=$?
    if [ "$rc" = 2 ] && [[ "$err" == *"$want"* ]]; then pass "refused: $*"; else fail "'$*': exit $rc, message '$err' (wanted '$want')"; fi
}
check_bad "--base BIN is required" --new "$vdbpack"
check_bad "is not an executable file" --base "$work/none"
check_bad "--set 'huge'" --base "$vdbpack" --set huge
check_bad "no run 'hc9-s1-t1'" --base "$vdbpack" --beds hc9-s1-t1
check_bad "unknown argument '--fast'" --base "$vdbpack" --fast

if [ "$failures" -gt 0 ]; then
    echo "$failures check(s) failed; work folder kept: $work" >&2
    exit 1
fi
rm -rf "$work"
echo "all checks passed"
