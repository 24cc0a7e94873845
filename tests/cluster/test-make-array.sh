#!/usr/bin/env bash
# End-to-end test of tools/cluster/make-array.sh (docs/cluster.md) with a fake sbatch
# first on PATH: it records each submission and emulates the job array by running the
# submitted script once per index of its --array range, with SLURM_ARRAY_TASK_ID and
# SLURM_CPUS_PER_TASK set, and a dependent job once the job it waits for has ended.
#
#   tests/cluster/test-make-array.sh VDBPACK [--keep]
#
# Packs the demo bed (data/beds/demo.toml, 0.75 mm voxels) 3 seeds x 2 sweep lines and
# checks that each array index packed exactly its table line (seed, overrides, thread
# count in run.json and effective-bed.toml), in its own folder; that the aggregate
# merged each set's runs; that a direct `vdbpack pack` with the same seed and one thread
# gives a byte-identical pellets.csv; that a re-submitted array leaves finished runs
# alone; that failed runs are named and re-run by index; that a run killed after a
# checkpoint is resumed by its task to the same bed, and a checkpoint of another run
# refused; that a folder holding another run is refused; and that bad inputs fail with messages naming them. 16-20 s on 2
# cores. Exit status 0 when every check passes; the work folder is removed unless
# --keep is given or a check fails.
set -uo pipefail

[ $# -ge 1 ] || { echo "usage: $0 VDBPACK [--keep]" >&2; exit 2; }
[ -x "$1" ] || { echo "$0: '$1' is not an executable vdbpack" >&2; exit 2; }
vdbpack=$(realpath "$1")
keep=0
[ "${2:-}" = --keep ] && keep=1
root=$(cd "$(dirname "$0")/../.." && pwd)
make_array=$root/tools/cluster/make-array.sh
bed=$root/data/beds/demo.toml
work=$(mktemp -d "${TMPDIR:-/tmp}/test-make-array.XXXXXX")

failures=0
fail() {
    echo "FAIL: $*" >&2
    failures=$((failures + 1))
}
pass() { echo "ok: $*"; }
finish() {
    if [ "$failures" -gt 0 ]; then
        echo "$failures check(s) failed; work folder kept: $work" >&2
        exit 1
    fi
    if [ "$keep" = 1 ]; then echo "all checks passed; work folder kept: $work"
    else rm -rf "$work"; echo "all checks passed"
    fi
    exit 0
}
# expect_failure CODE PATTERN DESCRIPTION -- COMMAND...: the command exits CODE and its
# stderr contains PATTERN (a fixed string).
expect_failure() {
    local code=$1 pattern=$2 what=$3
    shift 4
    local err rc
    err=$("$@" 2>&1 >/dev/null)
    rc=$?
    if [ "$rc" != "$code" ]; then fail "$what: exit $rc, expected $code; stderr: $err"
    elif [[ $err != *"$pattern"* ]]; then fail "$what: stderr lacks '$pattern': $err"
    else pass "$what (exit $code: ${err%%$'\n'*})"
    fi
}
# A run.json value, flattened: strings and numbers at the top level, lists as "a b c".
# (A parser of its own, not the scripts' line-based one, so that both are checked.)
flat_json() { tr -d '\n' <"$1" | sed 's/  */ /g'; }
json_value() { flat_json "$1" | grep -o "^{ \"$2\": [^,}]*\|[,{] \"$2\": [^,}]*" | head -1 | sed 's/.*": //; s/^"//; s/"$//'; }
json_list() { flat_json "$1" | grep -o "\"$2\": \[[^]]*\]" | head -1 | sed 's/^[^[]*\[ *//; s/ *\]$//; s/^"//; s/"$//; s/", "/ /g'; }

# -- The fake sbatch -----------------------------------------------------------------

export FAKE_SLURM=$work/slurm
mkdir -p "$work/bin" "$FAKE_SLURM"
echo 1000 >"$FAKE_SLURM/next-id"
cat >"$work/bin/sbatch" <<'EOF'
#!/usr/bin/env bash
# Fake sbatch: records "ID ARGS" in $FAKE_SLURM/submissions and runs the job at once,
# one task per --array index ("ID INDEX EXIT" in $FAKE_SLURM/tasks), its output in
# $FAKE_SLURM/ID_INDEX.out. Options on the command line win over #SBATCH lines.
set -uo pipefail
array="" cpus="" dependency="" parsable=0 script=""
parse() { # from: cli or file; the options
    local from=$1; shift
    while [ $# -gt 0 ]; do
        case "$1" in
        --array=*) array=${1#*=} ;;
        -a | --array) array=$2; shift ;;
        --cpus-per-task=*) cpus=${1#*=} ;;
        -c | --cpus-per-task) cpus=$2; shift ;;
        --dependency=*) dependency=${1#*=} ;;
        -d | --dependency) dependency=$2; shift ;;
        --parsable) parsable=1 ;;
        --job-name=* | --partition=* | --account=* | --mem=* | --time=* | --output=* | --qos=*) ;;
        -*) echo "sbatch: error: the fake sbatch does not know option '$1'" >&2; exit 1 ;;
        *)
            [ "$from" = cli ] || { echo "sbatch: error: bad #SBATCH line '$1'" >&2; exit 1; }
            script=$1; shift; script_args=("$@"); return ;;
        esac
        shift
    done
}
cli_array="" cli_cpus=""
script_args=()
parse cli "$@"
cli_array=$array cli_cpus=$cpus
[ -n "$script" ] && [ -f "$script" ] || { echo "sbatch: error: no batch script '$script'" >&2; exit 1; }
# #SBATCH lines up to the first line that is not a comment, as sbatch reads them.
array="" cpus=""
while IFS= read -r line; do
    case "$line" in
    '#SBATCH '*) read -r -a words <<<"${line#\#SBATCH }"; parse file "${words[@]}" ;;
    '#'* | '') ;;
    *) break ;;
    esac
done <"$script"
[ -z "$cli_array" ] || array=$cli_array
[ -z "$cli_cpus" ] || cpus=$cli_cpus

id=$(cat "$FAKE_SLURM/next-id")
echo $((id + 1)) >"$FAKE_SLURM/next-id"
echo "$id $*" >>"$FAKE_SLURM/submissions"

# A dependency: the job it names has ended (jobs run at submission); afterok needs
# every task of it to have exited 0, else this job never runs.
if [ -n "$dependency" ]; then
    [[ $dependency =~ ^(afterany|afterok):([0-9]+)$ ]] ||
        { echo "sbatch: error: the fake sbatch does not know dependency '$dependency'" >&2; exit 1; }
    dep=${BASH_REMATCH[2]}
    grep -q "^$dep " "$FAKE_SLURM/submissions" ||
        { echo "sbatch: error: Batch job submission failed: Job dependency problem" >&2; exit 1; }
    if [ "${BASH_REMATCH[1]}" = afterok ] && awk -v j="$dep" '$1 == j && $3 != 0 { bad = 1 } END { exit !bad }' "$FAKE_SLURM/tasks"; then
        echo "$id - never (DependencyNeverSatisfied)" >>"$FAKE_SLURM/tasks"
        [ "$parsable" = 1 ] && echo "$id" || echo "Submitted batch job $id"
        exit 0
    fi
fi

# The indices of --array: N, A-B, A-B:STEP, comma separated, an optional %LIMIT.
indices=()
if [ -n "$array" ]; then
    IFS=, read -r -a items <<<"${array%%%*}"
    for item in "${items[@]}"; do
        if [[ $item =~ ^([0-9]+)(-([0-9]+)(:([0-9]+))?)?$ ]]; then
            lo=${BASH_REMATCH[1]} hi=${BASH_REMATCH[3]:-${BASH_REMATCH[1]}} step=${BASH_REMATCH[5]:-1}
            for ((i = lo; i <= hi; i += step)); do indices+=("$i"); done
        else
            echo "sbatch: error: invalid --array '$array'" >&2; exit 1
        fi
    done
fi

run_task() { # index or "-"
    local env=(SLURM_JOB_ID="$id")
    [ -z "$cpus" ] || env+=(SLURM_CPUS_PER_TASK="$cpus")
    [ "$1" = - ] || env+=(SLURM_ARRAY_JOB_ID="$id" SLURM_ARRAY_TASK_ID="$1")
    env -u SLURM_ARRAY_TASK_ID -u SLURM_CPUS_PER_TASK "${env[@]}" bash "$script" "${script_args[@]}" \
        >"$FAKE_SLURM/${id}_$1.out" 2>&1
    echo "$id $1 $?" >>"$FAKE_SLURM/tasks"
}
if [ ${#indices[@]} -gt 0 ]; then
    for i in "${indices[@]}"; do run_task "$i"; done
else
    run_task -
fi
[ "$parsable" = 1 ] && echo "$id" || echo "Submitted batch job $id"
EOF
chmod +x "$work/bin/sbatch"
export PATH="$work/bin:$PATH"
touch "$FAKE_SLURM/tasks"

# -- Bad inputs: a clear message naming the file, option or value, a non-zero exit, and
# nothing written ------------------------------------------------------------------

printf '# only a comment\n\n   \n' >"$work/empty-sweep.txt"
printf 'packing.tap_amplitude=0.8\npacking.tap_amplitud=0.3\n' >"$work/typo-sweep.txt"
printf 'packing.tap_amplitude=0.8\ncontainer.height=50\npacking.tap_amplitude=0.8\n' >"$work/bad-sweep.txt"
: >"$work/a-file"
v="$work/never"
ma=(bash "$make_array" --vdbpack "$vdbpack")
expect_failure 2 "bed file '$work/nope.toml' does not exist" "missing bed file" -- \
    "${ma[@]}" "$work/nope.toml" --seeds 1-3 -o "$v"
expect_failure 2 "--seeds '1-x': expected seeds >= 0" "bad seed list" -- "${ma[@]}" "$bed" --seeds 1-x -o "$v"
expect_failure 2 "range '5-2' runs backwards" "backward seed range" -- "${ma[@]}" "$bed" --seeds 1,5-2 -o "$v"
expect_failure 2 "seed 3 is listed twice" "repeated seed" -- "${ma[@]}" "$bed" --seeds 1-4,3 -o "$v"
expect_failure 2 "--sweep file '$work/empty-sweep.txt' has no override lines" "empty sweep file" -- \
    "${ma[@]}" "$bed" --sweep "$work/empty-sweep.txt" -o "$v"
expect_failure 2 "--sweep file '$work/missing.txt' does not exist" "missing sweep file" -- \
    "${ma[@]}" "$bed" --sweep "$work/missing.txt" -o "$v"
expect_failure 2 "$work/bad-sweep.txt:2: override 'container.height=50': section 'container' cannot be overridden" \
    "sweep line of a fixed section" -- "${ma[@]}" "$bed" --sweep "$work/bad-sweep.txt" -o "$v"
expect_failure 2 "$work/bad-sweep.txt:3: the same overrides as line 1" "repeated sweep line" -- \
    "${ma[@]}" "$bed" --sweep "$work/bad-sweep.txt" -o "$v"
expect_failure 1 "did you mean packing.tap_amplitude?" "sweep key vdbpack rejects (with its own message)" -- \
    "${ma[@]}" "$bed" --sweep "$work/typo-sweep.txt" -o "$v"
expect_failure 1 "vdbpack rejects the run of $work/typo-sweep.txt:2" "rejected sweep line named by line" -- \
    "${ma[@]}" "$bed" --sweep "$work/typo-sweep.txt" -o "$v"
expect_failure 1 "thinner than one voxel" "override vdbpack rejects for the whole bed" -- \
    "${ma[@]}" "$bed" grid.voxel_size=5 --seeds 1-2 -o "$v"
expect_failure 2 "unknown option '--partitoin'" "unknown option" -- "${ma[@]}" "$bed" --seeds 1-2 -o "$v" --partitoin short
expect_failure 2 "--mem 'lots'" "bad --mem (reported with --time, all at once)" -- \
    "${ma[@]}" "$bed" --seeds 1-2 -o "$v" --time 1h --mem lots
expect_failure 2 "--time '1h'" "bad --time (reported with --mem, all at once)" -- \
    "${ma[@]}" "$bed" --seeds 1-2 -o "$v" --time 1h --mem lots
expect_failure 2 "no runs: give --seeds LIST and/or --sweep FILE" "no seeds and no sweep" -- "${ma[@]}" "$bed" -o "$v"
expect_failure 2 "give at most one of --no-report, --no-analysis and --analyze" "conflicting analysis options" -- \
    "${ma[@]}" "$bed" --seeds 1-2 -o "$v" --no-report --no-analysis
expect_failure 1 "cannot create output root '$work/a-file/out'" "output root below a file" -- \
    "${ma[@]}" "$bed" --seeds 1-2 -o "$work/a-file/out"
expect_failure 2 "--vdbpack '$work/a-file' is not an executable file" "vdbpack not executable" -- \
    bash "$make_array" "$bed" --seeds 1-2 -o "$v" --vdbpack "$work/a-file"
[ ! -e "$v" ] && pass "no output root was created by the failed calls" || fail "a failed call created $v"

# -- Write and submit the array: 3 seeds x 2 sweep lines -----------------------------

out=$work/sweep
cat >"$work/sweep.txt" <<'EOF'
# tap amplitude sweep
packing.tap_amplitude=0.8

packing.tap_amplitude=1.4 packing.rebound_probability=0.3   # and a looser bed
EOF
make_cmd=(bash "$make_array" "$bed" grid.voxel_size=0.75 --sweep "$work/sweep.txt" -o "$out" --vdbpack "$vdbpack"
    --cpus-per-task 2 --mem 500M --time 00:10:00 --partition short --no-report)
make_cmd+=(--seeds "1-2,5")
if ! "${make_cmd[@]}" --submit >"$work/submit.log" 2>&1; then
    fail "make-array.sh --submit failed:"
    cat "$work/submit.log" >&2
    finish
fi
grep -q "submitted array job 1000 (6 runs)" "$work/submit.log" && grep -q "submitted aggregate job 1001 (after job 1000 ends)" "$work/submit.log" &&
    pass "submitted: array job 1000 and aggregate job 1001" || fail "submit output: $(cat "$work/submit.log")"
expected_submissions="1000 --parsable $out/array.sbatch
1001 --parsable --dependency=afterany:1000 $out/aggregate.sbatch"
[ "$(cat "$FAKE_SLURM/submissions")" = "$expected_submissions" ] &&
    pass "sbatch called for the array, then for the aggregate with --dependency=afterany:1000" ||
    fail "sbatch calls: $(cat "$FAKE_SLURM/submissions")"
grep -qx '#SBATCH --array=0-5' "$out/array.sbatch" && grep -qx '#SBATCH --cpus-per-task=2' "$out/array.sbatch" &&
    grep -qx '#SBATCH --mem=500M' "$out/array.sbatch" && grep -qx '#SBATCH --time=00:10:00' "$out/array.sbatch" &&
    grep -qx '#SBATCH --partition=short' "$out/array.sbatch" &&
    pass "array.sbatch asks for --array=0-5, 2 cores, 500M, 10 min on partition short" ||
    fail "array.sbatch #SBATCH lines: $(grep '^#SBATCH' "$out/array.sbatch")"
tasks=$(awk '$1 == 1000 { print $2 ":" $3 }' "$FAKE_SLURM/tasks" | tr '\n' ' ')
[ "$tasks" = "0:0 1:0 2:0 3:0 4:0 5:0 " ] && pass "array tasks 0-5 each ran once and exited 0" ||
    fail "array tasks (index:exit): $tasks; logs in $FAKE_SLURM"
[ "$(awk '$1 == 1001 { print $2 ":" $3 }' "$FAKE_SLURM/tasks")" = "-:0" ] && pass "the aggregate job ran once and exited 0" ||
    { fail "aggregate job: $(grep '^1001 ' "$FAKE_SLURM/tasks")"; cat "$FAKE_SLURM"/1001_-.out >&2; }

# -- Each index ran exactly its table line --------------------------------------------

rows=$(grep -v '^#' "$out/runs.tsv")
[ "$(printf '%s\n' "$rows" | wc -l)" = 6 ] && [ "$(printf '%s\n' "$rows" | cut -f1 | tr '\n' ' ')" = "0 1 2 3 4 5 " ] &&
    pass "the table has runs 0-5" || fail "table: $rows"
[ "$(printf '%s\n' "$rows" | cut -f2 | tr '\n' ' ')" = "1 2 5 1 2 5 " ] && pass "the table has seeds 1, 2, 5 for each sweep line" ||
    fail "table seeds: $(printf '%s\n' "$rows" | cut -f2 | tr '\n' ' ')"
[ "$(printf '%s\n' "$rows" | cut -f5 | sort -u | wc -l)" = 6 ] && pass "six distinct run folders" || fail "run folders are not distinct"
declare -A sha_of=() inode_of=() dir_of=() seed_of=() ov_of=()
while IFS=$'\t' read -r index seed set overrides dir; do
    dir_of[$index]=$dir seed_of[$index]=$seed ov_of[$index]=$overrides
    rj=$dir/run.json
    if [ ! -f "$rj" ]; then fail "run $index: no $rj"; continue; fi
    want_ov="$overrides packing.seed=$seed"
    got_seed=$(json_value "$rj" seed) got_ov=$(json_list "$rj" overrides) got_threads=$(json_value "$rj" threads)
    got_stopped=$(json_value "$rj" stopped) got_bed=$(json_value "$rj" bed_file)
    if [ "$got_seed" = "$seed" ] && [ "$got_ov" = "$want_ov" ] && [ "$got_threads" = 2 ] &&
        [ "$got_stopped" = complete ] && [ "$got_bed" = "$bed" ]; then
        pass "run $index: run.json has seed $seed, overrides '$want_ov', 2 threads, complete"
    else
        fail "run $index: run.json seed '$got_seed' overrides '$got_ov' threads '$got_threads' stopped '$got_stopped' bed '$got_bed'; table: seed $seed overrides '$overrides'"
    fi
    # The overrides were applied to the bed, not just recorded.
    eff=$dir/effective-bed.toml
    want_tap=${overrides#*packing.tap_amplitude=}
    want_tap=${want_tap%% *}
    if grep -qE "^voxel_size = 0\.75( |$)" "$eff" && grep -qE "^seed = $seed( |$)" "$eff" &&
        grep -qE "^tap_amplitude = $want_tap( |$)" "$eff"; then
        pass "run $index: effective-bed.toml has voxel_size 0.75, seed $seed, tap_amplitude $want_tap"
    else
        fail "run $index: effective-bed.toml: $(grep -E '^(voxel_size|seed|tap_amplitude|rebound_probability) =' "$eff" | tr '\n' ';')"
    fi
    if [[ $overrides == *packing.rebound_probability=0.3* ]]; then
        grep -qE "^rebound_probability = 0\.3( |$)" "$eff" && pass "run $index: rebound_probability 0.3 applied" ||
            fail "run $index: rebound_probability not 0.3 in $eff"
    fi
    [ -f "$dir/summary.json" ] && [ ! -f "$dir/report.html" ] && pass "run $index: analysed without a report (--no-report)" ||
        fail "run $index: summary.json/report.html not as --no-report asks"
    sha_of[$index]=$(sha256sum <"$dir/pellets.csv" | cut -d' ' -f1)
    inode_of[$index]=$(stat -c %i "$dir/pellets.csv")
done <<<"$rows"
[ "$(printf '%s\n' "${sha_of[@]}" | sort -u | wc -l)" = 6 ] && pass "the six beds differ (the seed and overrides reached the packer)" ||
    fail "some runs packed identical beds"

# -- The aggregate ----------------------------------------------------------------------

for set in "packing.tap_amplitude=0.8" "packing.tap_amplitude=1.4+packing.rebound_probability=0.3"; do
    agg=$out/aggregate/$set/summary.json
    if [ ! -f "$agg" ]; then fail "no $agg"; continue; fi
    want_runs=$(printf '%s\n' "$rows" | awk -F'\t' -v s="$set" '$3 == s { print $5 }' | tr '\n' ' ' | sed 's/ $//')
    got_runs=$(json_list "$agg" runs)
    [ "$got_runs" = "$want_runs" ] && pass "aggregate of set $set names its 3 runs" ||
        fail "aggregate of set $set: runs '$got_runs', expected '$want_runs'"
    # Its bulk voidage is the mean of those runs' own.
    mean=$(for d in $want_runs; do json_value "$d/summary.json" bulk_voidage; done | awk '{ s += $1; n++ } END { printf "%.12f", s / n }')
    got=$(json_value "$agg" bulk_voidage)
    awk -v a="$mean" -v b="$got" 'BEGIN { d = a - b; exit !(b != "" && d < 1e-9 && d > -1e-9) }' &&
        pass "aggregate of set $set: bulk voidage $got = mean of its runs" ||
        fail "aggregate of set $set: bulk voidage '$got', mean of its runs $mean"
done
sets_tsv=$out/aggregate/sets.tsv
got_sets=$(tail -n +2 "$sets_tsv" 2>/dev/null | cut -f1,2 | tr '\t\n' ': ')
got_bulk=$(tail -n +2 "$sets_tsv" 2>/dev/null | cut -f3 | grep -cE '^0\.[0-9]+$')
[ "$got_sets" = "packing.tap_amplitude=0.8:3 packing.tap_amplitude=1.4+packing.rebound_probability=0.3:3 " ] && [ "$got_bulk" = 2 ] &&
    pass "sets.tsv lists both sets with 3 runs and a bulk voidage each" || fail "sets.tsv: $(cat "$sets_tsv" 2>/dev/null)"

# -- Determinism: the same seed packed directly, on one thread --------------------------

read -r -a ov4 <<<"${ov_of[4]}"
"$vdbpack" pack "$bed" -o "$work/direct" --seed "${seed_of[4]}" --threads 1 -q --no-analysis "${ov4[@]}" >"$work/direct.log" 2>&1 ||
    fail "direct vdbpack pack failed: $(cat "$work/direct.log")"
cmp -s "$work/direct/pellets.csv" "${dir_of[4]}/pellets.csv" &&
    pass "run 4 (seed ${seed_of[4]}, 2 threads in the array) = direct vdbpack pack on 1 thread: identical pellets.csv" ||
    fail "direct pack of run 4 differs from the array's: $work/direct/pellets.csv vs ${dir_of[4]}/pellets.csv"

# -- A re-submitted array leaves finished runs alone ------------------------------------

sbatch "$out/array.sbatch" >/dev/null
tasks=$(awk '$1 == 1002 { print $2 ":" $3 }' "$FAKE_SLURM/tasks" | tr '\n' ' ')
[ "$tasks" = "0:0 1:0 2:0 3:0 4:0 5:0 " ] && pass "re-submitted array: tasks 0-5 exited 0" || fail "re-submitted array tasks: $tasks"
kept=0
for i in 0 1 2 3 4 5; do
    grep -q "already finished in ${dir_of[$i]}" "$FAKE_SLURM/1002_$i.out" &&
        [ "$(stat -c %i "${dir_of[$i]}/pellets.csv")" = "${inode_of[$i]}" ] && kept=$((kept + 1))
done
[ "$kept" = 6 ] && pass "re-submitted array: all 6 finished runs kept (same pellets.csv file, 'already finished')" ||
    fail "re-submitted array repacked $((6 - kept)) finished run(s)"

# -- Failed runs: named by the aggregate, re-run by index -------------------------------

rm -rf "${dir_of[4]}"                                                       # never ran
sed -i 's/"stopped": "complete"/"stopped": "interrupted"/' "${dir_of[1]}/run.json" # hit the time limit
agg_before=$(sha256sum <"$out/aggregate/packing.tap_amplitude=0.8/summary.json")
expect_failure 1 "sbatch --array=1,4 $out/array.sbatch" "aggregate refuses and names runs 1 and 4 to re-run" -- \
    bash "$out/aggregate.sbatch"
[ "$(sha256sum <"$out/aggregate/packing.tap_amplitude=0.8/summary.json")" = "$agg_before" ] &&
    pass "the refused aggregate left the earlier one as it was" || fail "the refused aggregate rewrote summary.json"
sbatch --array=1,4 "$out/array.sbatch" >/dev/null
tasks=$(awk '$1 == 1003 { print $2 ":" $3 }' "$FAKE_SLURM/tasks" | tr '\n' ' ')
[ "$tasks" = "1:0 4:0 " ] && pass "--array=1,4 ran exactly runs 1 and 4" || fail "--array=1,4 ran: $tasks"
[ "$(stat -c %i "${dir_of[1]}/pellets.csv")" != "${inode_of[1]}" ] &&
    [ "$(sha256sum <"${dir_of[1]}/pellets.csv" | cut -d' ' -f1)" = "${sha_of[1]}" ] &&
    [ "$(sha256sum <"${dir_of[4]}/pellets.csv" | cut -d' ' -f1)" = "${sha_of[4]}" ] &&
    pass "runs 1 and 4 packed again, to the same beds as before" || fail "runs 1 and 4 after the re-run differ from the first packing"
same=0
for i in 0 2 3 5; do [ "$(stat -c %i "${dir_of[$i]}/pellets.csv")" = "${inode_of[$i]}" ] && same=$((same + 1)); done
[ "$same" = 4 ] && pass "the other runs were not touched" || fail "the re-run touched $((4 - same)) other run(s)"
bash "$out/aggregate.sbatch" >"$work/aggregate2.log" 2>&1 && pass "aggregate after the re-run succeeds" ||
    fail "aggregate after the re-run: $(cat "$work/aggregate2.log")"

# -- Repacking on request, without Slurm --------------------------------------------------

VDBPACK_REPACK=1 bash "$out/array.sbatch" 0 >"$work/repack.log" 2>&1 || fail "VDBPACK_REPACK=1 run 0 failed: $(cat "$work/repack.log")"
[ "$(stat -c %i "${dir_of[0]}/pellets.csv")" != "${inode_of[0]}" ] && [ "$(json_value "${dir_of[0]}/run.json" threads)" = 1 ] &&
    [ "$(sha256sum <"${dir_of[0]}/pellets.csv" | cut -d' ' -f1)" = "${sha_of[0]}" ] &&
    pass "VDBPACK_REPACK=1 bash array.sbatch 0: repacked here on 1 thread, the same bed" ||
    fail "VDBPACK_REPACK=1 did not repack run 0 as expected"
expect_failure 2 "no run index" "array script without an index" -- env -u SLURM_ARRAY_TASK_ID bash "$out/array.sbatch"
expect_failure 2 "run 6 is not in $out/runs.tsv (it has runs 0-5)" "array index beyond the table" -- bash "$out/array.sbatch" 6

# -- A run killed before it finished goes on from its checkpoint --------------------------

# killed_after_checkpoint LOG BED -o OUT ARGS...: vdbpack pack with a checkpoint every 5 steps,
# killed (SIGKILL: no last checkpoint, no outputs) as soon as its first checkpoint exists.
killed_after_checkpoint() {
    local log=$1 out=$4 pid i
    shift
    "$vdbpack" pack "$@" -q --checkpoint-steps 5 >"$log" 2>&1 &
    pid=$!
    for ((i = 0; i < 2000; ++i)); do
        [ -f "$out/checkpoint.vdbpack" ] && break
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.01
    done
    { kill -KILL "$pid" && wait "$pid"; } 2>/dev/null
}

# Run 2 as its task packs it, killed after a checkpoint; then its task, which resumes it
# (on 1 thread where the killed run had 2).
rm -rf "${dir_of[2]}"
read -r -a ov2 <<<"${ov_of[2]}"
killed_after_checkpoint "$work/killed.log" "$bed" -o "${dir_of[2]}" --seed "${seed_of[2]}" --threads 2 --no-report "${ov2[@]}"
if [ ! -f "${dir_of[2]}/checkpoint.vdbpack" ] || [ -f "${dir_of[2]}/pellets.csv" ]; then
    fail "no killed run to resume: run 2 ended before a checkpoint was written ($(cat "$work/killed.log"))"
else
    bash "$out/array.sbatch" 2 >"$work/resume.log" 2>&1 || fail "array.sbatch 2 after the kill failed: $(cat "$work/resume.log")"
    grep -q "holds the checkpoint of a run that did not finish; going on from it" "$work/resume.log" &&
        grep -q "vdbpack: resuming ${dir_of[2]} from step" "$work/resume.log" &&
        [ "$(sha256sum <"${dir_of[2]}/pellets.csv" | cut -d' ' -f1)" = "${sha_of[2]}" ] &&
        [ ! -e "${dir_of[2]}/checkpoint.vdbpack" ] && [ "$(json_value "${dir_of[2]}/run.json" resumes)" = 1 ] &&
        pass "bash array.sbatch 2 after a SIGKILL: resumed from the checkpoint ($(grep -o 'from step [0-9]*' "$work/resume.log")), the same pellets.csv as the uninterrupted run" ||
        fail "run 2 after the kill: not resumed to the same bed: $(cat "$work/resume.log")"
fi
# A folder that holds only the checkpoint of another run (an override more): the task
# refuses it, naming the override, and leaves the checkpoint.
rm -rf "${dir_of[2]}"
killed_after_checkpoint "$work/other.log" "$bed" -o "${dir_of[2]}" --seed "${seed_of[2]}" --threads 1 --no-report "${ov2[@]}" \
    packing.tap_amplitude=0.5
if [ -f "${dir_of[2]}/checkpoint.vdbpack" ]; then
    before=$(sha256sum <"${dir_of[2]}/checkpoint.vdbpack")
    expect_failure 1 "packing.tap_amplitude" "the checkpoint of another run (an override more) is refused, naming the override" -- \
        bash "$out/array.sbatch" 2
    [ "$(sha256sum <"${dir_of[2]}/checkpoint.vdbpack")" = "$before" ] && [ ! -e "${dir_of[2]}/pellets.csv" ] &&
        pass "the refused resume left the other run's checkpoint as it was, and wrote no bed" ||
        fail "the refused resume changed the folder"
else
    fail "no checkpoint of the other run to refuse: it ended first ($(cat "$work/other.log"))"
fi
rm -rf "${dir_of[2]}"
bash "$out/array.sbatch" 2 >/dev/null 2>&1 || fail "array.sbatch 2 after removing the folder failed"

# -- Another table into the same root ---------------------------------------------------

table_before=$(sha256sum <"$out/runs.tsv")
"${make_cmd[@]}" >/dev/null 2>&1 && pass "the same make-array.sh command again: accepted (same runs)" ||
    fail "make-array.sh refused to rewrite an identical table"
expect_failure 1 "'$out/runs.tsv' already lists other runs" "a different table into the same root is refused" -- \
    "${make_cmd[@]}" --seeds 1-3
[ "$(sha256sum <"$out/runs.tsv")" = "$table_before" ] && pass "the refused call left runs.tsv as it was" || fail "runs.tsv changed"
other=("${make_cmd[@]/grid.voxel_size=0.75/grid.voxel_size=0.6}")
"${other[@]}" --force >/dev/null 2>&1 || fail "make-array.sh --force failed"
inode=$(stat -c %i "${dir_of[3]}/pellets.csv")
expect_failure 1 "${dir_of[3]} holds a different run" "a run folder holding another run is refused" -- bash "$out/array.sbatch" 3
[ "$(stat -c %i "${dir_of[3]}/pellets.csv")" = "$inode" ] && pass "the other run's folder was not touched" ||
    fail "the refused task rewrote ${dir_of[3]}"

finish
