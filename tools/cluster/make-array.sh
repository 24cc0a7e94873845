#!/usr/bin/env bash
# Write a Slurm job array that packs replicates and parameter sweeps of one bed file:
# a run table (one line per run: index, seed, set, overrides, folder), an array job
# whose task N packs line N of the table into that run's own folder, and a final job
# that merges the runs with `vdbpack aggregate`. docs/cluster.md shows it at work.
#
#   tools/cluster/make-array.sh BED.toml [KEY=VALUE ...] -o OUTROOT
#       [--seeds LIST] [--sweep FILE] [--vdbpack PATH]
#       [--partition P] [--account A] [--time T] [--cpus-per-task N] [--mem M]
#       [--max-parallel K] [--job-name NAME] [--sbatch-option OPT]...
#       [--no-report | --no-analysis | --analyze OPTIONS] [--repack] [--force]
#       [--no-check] [--submit]
#
# Preconditions: bash 4.4+, coreutils and awk on the login node and the compute nodes,
# and one file system that both see (the bed file, the vdbpack binary and OUTROOT are
# written into the scripts as absolute paths). Exit status: 0 written (and submitted
# with --submit); 1 a file's content, a rejected override, an unwritable OUTROOT or a
# failed sbatch; 2 a bad command line (unknown option, bad value, missing file).
set -euo pipefail

prog=make-array.sh

usage() {
    cat <<'EOF'
usage: tools/cluster/make-array.sh BED.toml [KEY=VALUE ...] -o OUTROOT [OPTIONS]

Write OUTROOT/runs.tsv (the run table), OUTROOT/array.sbatch (one array task per run)
and OUTROOT/aggregate.sbatch (vdbpack aggregate over the runs), and print how to submit
them. Each run packs BED.toml with the KEY=VALUE overrides given here (for every run),
those of one --sweep line and one seed of --seeds: every sweep line with every seed.

Runs:
  BED.toml              the bed file (docs/bed-file.md)
  KEY=VALUE             overrides for every run, as for `vdbpack pack` (grid.voxel_size=0.5)
  --seeds LIST          seeds: ranges and single seeds, e.g. 1-16 or 1,2,5 or 1-4,10
  --sweep FILE          one run set per line: KEY=VALUE overrides separated by spaces;
                        blank lines and '#' comments are skipped
  -o, --out OUTROOT     folder of the table, the scripts, runs/ and aggregate/ (created)
  --vdbpack PATH        the vdbpack program (default: vdbpack on PATH)

Slurm (per array task):
  --partition P         partition (default: the cluster's)
  --account A           account to charge (default: the cluster's)
  --time T              time limit per run, Slurm's format (default 01:00:00)
  --cpus-per-task N     cores per run, passed to vdbpack pack --threads (default 2)
  --mem M               memory per run, e.g. 500M or 4G (default 2G)
  --max-parallel K      at most K runs at once (--array=0-N%K)
  --job-name NAME       job name (default vdbpack-BEDNAME)
  --sbatch-option OPT   another #SBATCH line, e.g. --sbatch-option=--qos=short (repeatable)

Analysis:
  (default)             vdbpack pack analyses each run and writes its report
  --no-report           analyse, but write no report.html or pictures (faster)
  --no-analysis         pack only; no aggregate job
  --analyze "OPTIONS"   pack without analysis, then run `vdbpack analyze BED.vdb OPTIONS`
                        in each run folder (e.g. "--rings 50 --orientation-bins 18")

Safety:
  --repack              the array repacks runs that already finished (default: a task
                        whose folder holds its finished run leaves it and exits with
                        that run's code; VDBPACK_REPACK=1 at submission does the same)
  --force               replace a run table in OUTROOT that lists other runs
  --no-check            do not check the bed and overrides with vdbpack on this machine
  --submit              submit the array and the aggregate job (after it) with sbatch
  -h, --help            this help
EOF
}

die() {
    echo "$prog: error: $*" >&2
    exit 1
}

usage_error() {
    echo "$prog: error: $*" >&2
    echo "$prog: run '$prog --help' for the options" >&2
    exit 2
}

# -- Command line ------------------------------------------------------------------

bed=""
common=()
seeds_spec=""
sweep_file=""
out=""
vdbpack=""
partition=""
account=""
time_limit="01:00:00"
cpus=2
mem="2G"
max_parallel=""
job_name=""
sbatch_extra=()
analysis="pack"  # pack: pack analyses; no-report; none; separate: vdbpack analyze
analyze_options=""
repack=0
force=0
check=1
submit=0

# Options take their value as the next word or after '='; need_value sets value and
# how many words the option used.
need_value() { # has_value option [next word]
    if [ "$1" = 1 ]; then
        shift_by=1
    else
        [ $# -ge 3 ] || usage_error "option $2 needs a value"
        value=$3
        shift_by=2
    fi
}
analysis_options=()
while [ $# -gt 0 ]; do
    arg=$1
    value=""
    has_value=0
    case "$arg" in
    --*=*) value=${arg#*=}; arg=${arg%%=*}; has_value=1 ;;
    esac
    shift_by=1
    case "$arg" in
    -h | --help) usage; exit 0 ;;
    --seeds) need_value "$has_value" "$@"; seeds_spec=$value ;;
    --sweep) need_value "$has_value" "$@"; sweep_file=$value ;;
    -o | --out) need_value "$has_value" "$@"; out=$value ;;
    --vdbpack) need_value "$has_value" "$@"; vdbpack=$value ;;
    --partition) need_value "$has_value" "$@"; partition=$value ;;
    --account) need_value "$has_value" "$@"; account=$value ;;
    --time) need_value "$has_value" "$@"; time_limit=$value ;;
    --cpus-per-task) need_value "$has_value" "$@"; cpus=$value ;;
    --mem) need_value "$has_value" "$@"; mem=$value ;;
    --max-parallel) need_value "$has_value" "$@"; max_parallel=$value ;;
    --job-name) need_value "$has_value" "$@"; job_name=$value ;;
    --sbatch-option) need_value "$has_value" "$@"; sbatch_extra+=("$value") ;;
    --analyze)
        need_value "$has_value" "$@"
        analysis=separate
        analyze_options=$value
        analysis_options+=("$arg")
        ;;
    --no-report | --no-analysis | --repack | --force | --no-check | --submit)
        [ "$has_value" = 0 ] || usage_error "option $arg takes no value (got '$1')"
        case "$arg" in
        --no-report) analysis=no-report; analysis_options+=("$arg") ;;
        --no-analysis) analysis=none; analysis_options+=("$arg") ;;
        --repack) repack=1 ;;
        --force) force=1 ;;
        --no-check) check=0 ;;
        --submit) submit=1 ;;
        esac
        ;;
    -*) usage_error "unknown option '$1'" ;;
    *=*) common+=("$arg") ;;
    *)
        [ -z "$bed" ] || usage_error "a second bed file '$arg': give one bed file (overrides are KEY=VALUE)"
        bed=$arg
        ;;
    esac
    shift "$shift_by"
done
[ ${#analysis_options[@]} -le 1 ] ||
    usage_error "${analysis_options[*]}: give at most one of --no-report, --no-analysis and --analyze"

# -- Check the inputs: every problem of the command line at once ---------------------

problems=()
problem() { problems+=("$*"); }

[ -n "$bed" ] || problem "no bed file: give BED.toml as the first argument"
if [ -n "$bed" ]; then
    if [ ! -e "$bed" ]; then problem "bed file '$bed' does not exist"
    elif [ ! -f "$bed" ]; then problem "bed file '$bed' is not a file"
    elif [ ! -r "$bed" ]; then problem "bed file '$bed' is not readable"
    fi
fi
[ -n "$out" ] || problem "no output root: give -o OUTROOT"
case "$out" in
*[[:space:]%]*) problem "output root '$out' contains a space or '%': Slurm's --output cannot take it; choose another -o" ;;
esac
[ -n "$seeds_spec" ] || [ -n "$sweep_file" ] ||
    problem "no runs: give --seeds LIST and/or --sweep FILE (a single run needs no array: use vdbpack pack)"
if [ -n "$sweep_file" ] && [ ! -f "$sweep_file" ]; then
    problem "--sweep file '$sweep_file' does not exist"
fi
[[ $cpus =~ ^[1-9][0-9]{0,3}$ ]] || problem "--cpus-per-task '$cpus': expected a whole number >= 1"
[[ $mem =~ ^[0-9]+[KMGTkmgt]?$ ]] || problem "--mem '$mem': expected a number with an optional unit K, M, G or T (e.g. 500M, 4G)"
[[ $time_limit =~ ^([0-9]+-[0-9]+(:[0-9]+(:[0-9]+)?)?|[0-9]+(:[0-9]+(:[0-9]+)?)?|UNLIMITED|infinite)$ ]] ||
    problem "--time '$time_limit': expected Slurm's format MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS"
[ -z "$max_parallel" ] || [[ $max_parallel =~ ^[1-9][0-9]*$ ]] ||
    problem "--max-parallel '$max_parallel': expected a whole number >= 1"
for name in partition account job_name; do
    v=${!name}
    [ -z "$v" ] || [[ $v =~ ^[A-Za-z0-9_.,+-]+$ ]] ||
        problem "--${name//_/-} '$v': expected letters, digits and _ . , + - only"
done
for opt in "${sbatch_extra[@]}"; do
    [[ $opt =~ ^-[^[:cntrl:]]*$ ]] || problem "--sbatch-option '$opt': expected an sbatch option starting with '-', e.g. --qos=short"
    case "$opt" in
    --array* | -a* | --output* | -o* | --cpus-per-task* | -c*)
        problem "--sbatch-option '$opt': this script sets that option itself (use --max-parallel, --cpus-per-task)" ;;
    esac
done
analyze_words=()
if [ "$analysis" = separate ]; then
    read -r -a analyze_words <<<"$analyze_options"
    for w in "${analyze_words[@]}"; do
        case "$w" in
        -o | --out | --out=* | --poses | --poses=* | -j | --threads | --threads=* | -q | --quiet)
            problem "--analyze '$analyze_options': '$w' is set by the array (each run is analysed in its own folder, with --threads from --cpus-per-task)" ;;
        esac
    done
fi

# One override: SECTION.KEY=VALUE of a section that overrides may change.
# Prints nothing when it is well formed, else what is wrong with it.
override_problem() {
    local t=$1
    if ! [[ $t =~ ^([a-z]+)\.([a-z][a-z0-9_]*)=(.+)$ ]]; then
        echo "'$t' is not SECTION.KEY=VALUE"
        return
    fi
    local section=${BASH_REMATCH[1]}
    if ! [[ $section =~ ^(grid|feed|packing|analysis)$ ]]; then
        echo "'$t': section '$section' cannot be overridden (only grid, feed, packing, analysis; change the others in the bed file)"
    elif [[ $t == *\\* ]]; then
        echo "'$t': a backslash is not supported in an override value"
    fi
}

declare -A common_keys=()
for t in "${common[@]}"; do
    p=$(override_problem "$t")
    if [ -n "$p" ]; then problem "override $p"; continue; fi
    k=${t%%=*}
    [ -z "${common_keys[$k]:-}" ] || problem "override $k given twice ('${common_keys[$k]}', '$t')"
    common_keys[$k]=$t
done
if [ -n "${common_keys[packing.seed]:-}" ] && [ -n "$seeds_spec" ]; then
    problem "override '${common_keys[packing.seed]}' and --seeds '$seeds_spec' both set the seed: give one of them"
fi

# Seeds: ranges A-B and single seeds, comma separated, each seed once.
seeds=()
if [ -n "$seeds_spec" ]; then
    declare -A seen_seed=()
    ok=1
    IFS=, read -r -a items <<<"$seeds_spec,"
    [[ $seeds_spec != *,,* && $seeds_spec != ,* && $seeds_spec != *, ]] || ok=0
    for item in "${items[@]}"; do
        if [[ $item =~ ^([0-9]{1,18})(-([0-9]{1,18}))?$ ]]; then
            lo=$((10#${BASH_REMATCH[1]}))
            hi=$lo
            [ -z "${BASH_REMATCH[3]}" ] || hi=$((10#${BASH_REMATCH[3]}))
            if [ "$hi" -lt "$lo" ]; then
                problem "--seeds '$seeds_spec': range '$item' runs backwards (write $hi-$lo)"
                continue
            fi
            if [ $((hi - lo)) -ge 100000 ] || [ ${#seeds[@]} -ge 100000 ]; then
                problem "--seeds '$seeds_spec': more than 100000 seeds"
                break
            fi
            for ((s = lo; s <= hi; s++)); do
                if [ -n "${seen_seed[$s]:-}" ]; then
                    problem "--seeds '$seeds_spec': seed $s is listed twice"
                    break 2
                fi
                seen_seed[$s]=1
                seeds+=("$s")
            done
        else
            ok=0
        fi
    done
    [ "$ok" = 1 ] || problem "--seeds '$seeds_spec': expected seeds >= 0 and ranges separated by commas, e.g. 1-16 or 1,2,5 or 1-4,10"
fi

# Sweep lines: each a set of overrides; all the file's problems at once, by line.
problems_before_sweep=${#problems[@]}
sets=()          # the overrides of each set (space separated), in file order
set_lines=()     # the line of the file each set came from
if [ -n "$sweep_file" ] && [ -f "$sweep_file" ]; then
    if [ ! -r "$sweep_file" ]; then
        problem "--sweep file '$sweep_file' is not readable"
    else
        declare -A seen_set=()
        n=0
        while IFS= read -r raw || [ -n "$raw" ]; do
            n=$((n + 1))
            text=${raw%%#*}
            read -r -a tokens <<<"$text"
            [ ${#tokens[@]} -gt 0 ] || continue
            declare -A keys=()
            bad=0
            for t in "${tokens[@]}"; do
                p=$(override_problem "$t")
                if [ -n "$p" ]; then problem "$sweep_file:$n: override $p"; bad=1; continue; fi
                k=${t%%=*}
                if [ -n "${keys[$k]:-}" ]; then problem "$sweep_file:$n: $k set twice on one line"; bad=1; fi
                if [ -n "${common_keys[$k]:-}" ]; then
                    problem "$sweep_file:$n: $k is also set for every run on the command line ('${common_keys[$k]}'); set it in one place"
                    bad=1
                fi
                if [ "$k" = packing.seed ] && [ -n "$seeds_spec" ]; then
                    problem "$sweep_file:$n: '$t' and --seeds both set the seed: give one of them"
                    bad=1
                fi
                keys[$k]=1
            done
            unset keys
            [ "$bad" = 0 ] || continue
            canon=$(printf '%s\n' "${tokens[@]}" | LC_ALL=C sort | tr '\n' ' ')
            if [ -n "${seen_set[$canon]:-}" ]; then
                problem "$sweep_file:$n: the same overrides as line ${seen_set[$canon]}: each line must be a different run"
                continue
            fi
            seen_set[$canon]=$n
            sets+=("${tokens[*]}")
            set_lines+=("$n")
        done <"$sweep_file"
        if [ ${#sets[@]} -eq 0 ] && [ ${#problems[@]} -eq "$problems_before_sweep" ]; then
            problem "--sweep file '$sweep_file' has no override lines (only blank lines and comments): give one set of KEY=VALUE overrides per line"
        fi
    fi
fi

# The vdbpack program.
if [ -z "$vdbpack" ]; then
    vdbpack=$(command -v vdbpack || true)
    [ -n "$vdbpack" ] || problem "no vdbpack on PATH: give --vdbpack PATH (e.g. build/bin/vdbpack)"
elif [ ! -f "$vdbpack" ] || [ ! -x "$vdbpack" ]; then
    problem "--vdbpack '$vdbpack' is not an executable file"
fi

if [ ${#problems[@]} -gt 0 ]; then
    for p in "${problems[@]}"; do echo "$prog: error: $p" >&2; done
    echo "$prog: run '$prog --help' for the options" >&2
    exit 2
fi

# -- Absolute paths, the program's version ------------------------------------------

bed=$(realpath -- "$bed")
out=$(realpath -m -- "$out")
vdbpack=$(realpath -- "$vdbpack")
version=$("$vdbpack" --version 2>&1) || die "'$vdbpack --version' failed: $version"
bed_sha=$(sha256sum <"$bed" | cut -d' ' -f1)
bed_name=$(basename -- "$bed" .toml)
[ -n "$job_name" ] || job_name="vdbpack-$(printf '%s' "$bed_name" | tr -c 'A-Za-z0-9_.-' '_')"

# -- The runs ------------------------------------------------------------------------

# A set's folder name: its overrides joined by '+', made safe for a file name; set-NN
# (the line of the sweep file) when those would be too long or two sets would share a
# name.
[ ${#sets[@]} -gt 0 ] || { sets=(""); set_lines=(0); }
labels=()
declare -A seen_label=()
use_numbers=0
for s in "${sets[@]}"; do
    l=$(printf '%s' "$s" | tr ' ' '+' | tr -c 'A-Za-z0-9._=+-' '_')
    [ -n "$l" ] || l="base"
    if [ ${#l} -gt 100 ] || [ -n "${seen_label[$l]:-}" ]; then use_numbers=1; fi
    seen_label[$l]=1
    labels+=("$l")
done
if [ "$use_numbers" = 1 ]; then
    for i in "${!sets[@]}"; do labels[i]=$(printf 'set-%02d' "${set_lines[i]}"); done
fi

n_sets=${#sets[@]}
n_seeds=${#seeds[@]}
[ "$n_seeds" -gt 0 ] || seeds=("-")
table_rows=""
index=0
for i in "${!sets[@]}"; do
    overrides="${common[*]}${common[*]:+${sets[i]:+ }}${sets[i]}"
    [ -n "$overrides" ] || overrides="-"
    for seed in "${seeds[@]}"; do
        if [ -n "$sweep_file" ]; then dir="$out/runs/${labels[i]}"; else dir="$out/runs"; fi
        [ "$seed" = "-" ] || dir="$dir/seed-$seed"
        table_rows+="$index"$'\t'"$seed"$'\t'"${labels[i]}"$'\t'"$overrides"$'\t'"$dir"$'\n'
        index=$((index + 1))
    done
done
n_runs=$index
[ "$n_runs" -le 1001 ] ||
    echo "$prog: warning: $n_runs runs: more than Slurm's default MaxArraySize (1001); check 'scontrol show config | grep MaxArraySize'" >&2

# -- Check the bed and every set of overrides with vdbpack itself --------------------
# `vdbpack pack` checks the bed file, the overrides and the output folder before it
# packs anything; an output folder below a file cannot be created, so this packs
# nothing and reports the first two as a real run would.
if [ "$check" = 1 ]; then
    scratch=$(mktemp -d)
    trap 'rm -rf -- "$scratch"' EXIT
    : >"$scratch/file"
    failed=0
    for i in "${!sets[@]}"; do
        read -r -a words <<<"${common[*]} ${sets[i]}"
        seed_opt=()
        [ "${seeds[0]}" = "-" ] || seed_opt=(--seed "${seeds[0]}")
        msg=$("$vdbpack" pack "$bed" -o "$scratch/file/x" -q "${seed_opt[@]}" "${words[@]}" 2>&1 >/dev/null) && rc=0 || rc=$?
        if [ "$rc" -ne 0 ] && [[ $msg == *"cannot create output folder '$scratch/file/x'"* ]]; then continue; fi
        where="the command line"
        [ -z "$sweep_file" ] || where="$sweep_file:${set_lines[i]}"
        echo "$prog: error: vdbpack rejects the run of $where (exit $rc):" >&2
        printf '%s\n' "$msg" | sed 's/^/  /' >&2
        failed=1
    done
    [ "$failed" = 0 ] ||
        die "nothing written; fix the bed file or the overrides (or give --no-check when vdbpack cannot run on this machine)"
fi

# -- The output root -----------------------------------------------------------------

mkdir_error=$(mkdir -p -- "$out" 2>&1) ||
    die "cannot create output root '$out': ${mkdir_error#mkdir: }"
[ -d "$out" ] || die "output root '$out' is not a folder"
probe=$(mktemp "$out/.make-array-probe.XXXXXX" 2>/dev/null) ||
    die "output root '$out' is not writable (cannot create a file in it)"
rm -f -- "$probe"

# -- The run table -------------------------------------------------------------------

table="$out/runs.tsv"
if [ -f "$table" ] && [ "$force" = 0 ]; then
    if [ "$(grep -v '^#' "$table")" != "$(printf '%s' "$table_rows")" ] ||
        ! grep -qxF "# bed"$'\t'"$bed"$'\t'"$bed_sha" "$table"; then
        die "'$table' already lists other runs (another bed, seeds or overrides): choose another -o, or give --force to replace the table (run folders that then hold another run are refused, not overwritten)"
    fi
fi
mkdir -p -- "$out/logs" "$out/runs"
{
    echo "# vdbpack run table, written by tools/cluster/make-array.sh ($version)"
    printf '# bed\t%s\t%s\n' "$bed" "$bed_sha"
    printf '# index\tseed\tset\toverrides\tfolder\n'
    printf '%s' "$table_rows"
} >"$table.tmp.$$"
mv -f -- "$table.tmp.$$" "$table"

# -- The array job -------------------------------------------------------------------

sbatch_common() { # job-name cpus mem time
    echo "#SBATCH --job-name=$1"
    [ -z "$partition" ] || echo "#SBATCH --partition=$partition"
    [ -z "$account" ] || echo "#SBATCH --account=$account"
    echo "#SBATCH --cpus-per-task=$2"
    echo "#SBATCH --mem=$3"
    echo "#SBATCH --time=$4"
    local o
    for o in "${sbatch_extra[@]}"; do echo "#SBATCH $o"; done
}

case "$analysis" in
pack) pack_options=() ;;
no-report) pack_options=(--no-report) ;;
none | separate) pack_options=(--no-analysis) ;;
esac

array_spec="0-$((n_runs - 1))${max_parallel:+%$max_parallel}"
array_script="$out/array.sbatch"
aggregate_script="$out/aggregate.sbatch"
{
    echo "#!/bin/bash"
    sbatch_common "$job_name" "$cpus" "$mem" "$time_limit"
    echo "#SBATCH --array=$array_spec"
    echo "#SBATCH --output=$out/logs/%x-%A_%a.out"
    cat <<'EOF'
# One run of the table per array task: task N packs line N of runs.tsv into the run's
# own folder. Written by tools/cluster/make-array.sh (docs/cluster.md).
#   sbatch array.sbatch                 all runs
#   sbatch --array=3,7 array.sbatch     runs 3 and 7 again
#   bash array.sbatch 3                 run 3 here, without Slurm
# A run that already finished in its folder is left as it is (VDBPACK_REPACK=1 repacks
# it); one that was stopped goes on from its checkpoint; a folder that holds another run
# is refused.
set -euo pipefail
EOF
    printf 'TABLE=%q\n' "$table"
    printf 'VDBPACK=%q\n' "$vdbpack"
    printf 'BED=%q\n' "$bed"
    printf 'BED_SHA256=%q\n' "$bed_sha"
    printf 'PACK_OPTIONS=(%s)\n' "${pack_options[*]}"
    printf 'ANALYZE_OPTIONS=(%s)\n' "$(if [ ${#analyze_words[@]} -gt 0 ]; then printf '%q ' "${analyze_words[@]}"; fi)"
    printf 'ANALYSIS=%q  # pack, no-report, none or separate (vdbpack analyze after the pack)\n' "$analysis"
    printf 'REPACK=${VDBPACK_REPACK:-%d}\n' "$repack"
    cat <<'EOF'

me=array.sbatch
fail() { # code message
    echo "$me: error: $2" >&2
    exit "$1"
}

# A top-level string or list of a run.json (vdbpack writes it with two-space indents).
json_string() { sed -n "s/^  \"$2\": \"\\(.*\\)\",\\{0,1\\}\$/\\1/p" "$1" | sed 's/\\"/"/g'; }
json_list() {
    awk -v key="\"$2\": [" '
        index($0, "  " key "]") == 1 { exit }
        index($0, "  " key) == 1 { on = 1; next }
        on && /^  \]/ { exit }
        on { sub(/^ *"/, ""); sub(/",?$/, ""); gsub(/\\"/, "\""); print }' "$1"
}

# The run: line INDEX of the table.
index=${1:-${SLURM_ARRAY_TASK_ID:-}}
[[ $index =~ ^[0-9]+$ ]] ||
    fail 2 "no run index: give it as the first argument or in SLURM_ARRAY_TASK_ID (got '$index')"
line=$(awk -F'\t' -v i="$index" '!/^#/ && $1 == i' "$TABLE")
[ -n "$line" ] || fail 2 "run $index is not in $TABLE (it has runs 0-$(($(grep -vc '^#' "$TABLE") - 1)))"
IFS=$'\t' read -r _ seed set overrides dir <<<"$line"
ov=()
[ "$overrides" = "-" ] || read -r -a ov <<<"$overrides"
seed_opt=()
expected=("${ov[@]}")
if [ "$seed" != "-" ]; then
    seed_opt=(--seed "$seed")
    expected+=("packing.seed=$seed")
fi
threads=${SLURM_CPUS_PER_TASK:-1}
what="run $index (seed $seed, set $set)"

# The same bed file as when the table was written.
[ -f "$BED" ] || fail 1 "bed file $BED does not exist on $(hostname)"
if command -v sha256sum >/dev/null; then
    [ "$(sha256sum <"$BED" | cut -d' ' -f1)" = "$BED_SHA256" ] ||
        fail 1 "bed file $BED changed since $TABLE was written: restore it, or write the table again with make-array.sh (into another -o to keep these runs)"
fi

# A folder that holds a run: the same run, finished, is kept; another run is refused.
if [ -f "$dir/run.json" ]; then
    recorded=$(json_list "$dir/run.json" overrides)
    want=$(if [ ${#expected[@]} -gt 0 ]; then printf '%s\n' "${expected[@]}"; fi)
    if [ "$(json_string "$dir/run.json" bed_file)" != "$BED" ] || [ "$recorded" != "$want" ]; then
        fail 1 "$dir holds a different run (bed $(json_string "$dir/run.json" bed_file), overrides: $(echo $recorded)) than $what of $TABLE (bed $BED, overrides: ${expected[*]}); remove the folder or write the table into another -o"
    fi
    stopped=$(json_string "$dir/run.json" stopped)
    case "$stopped" in
    complete) code=0 ;;
    feed_blocked) code=3 ;;
    max_steps) code=4 ;;
    *) code="" ;;
    esac
    files_done=1
    case "$ANALYSIS" in
    pack) need=(summary.json radial.csv axial.csv report.html) ;;
    no-report | separate) need=(summary.json radial.csv axial.csv) ;;
    none) need=() ;;
    esac
    for f in pellets.csv bed.vdb "${need[@]}"; do [ -f "$dir/$f" ] || files_done=0; done
    if [ -n "$code" ] && [ "$files_done" = 1 ] && [ "$REPACK" != 1 ]; then
        echo "$me: $what already finished in $dir (\"stopped\": \"$stopped\", exit $code); not repacked (VDBPACK_REPACK=1 repacks it)"
        exit "$code"
    fi
    [ -f "$dir/checkpoint.vdbpack" ] && [ "$REPACK" != 1 ] ||
        echo "$me: $what: $dir holds an unfinished or earlier try (\"stopped\": \"${stopped:-?}\"); packing it again" >&2
fi

# Pack, then analyse when the analysis is a step of its own. A run stopped before it
# finished (a time limit, a pre-emption, a node that failed, a requeue) left a checkpoint:
# it goes on from there, to the very bed it would have packed (vdbpack checks that the
# bed file and the overrides are the run's; VDBPACK_REPACK=1 starts it afresh).
mkdir -p "$dir"
if [ -f "$dir/checkpoint.vdbpack" ] && [ "$REPACK" != 1 ]; then
    echo "$me: $what: $dir holds the checkpoint of a run that did not finish; going on from it" >&2
    pack=("$VDBPACK" pack "$BED" --resume "$dir" --threads "$threads" "${seed_opt[@]}" "${PACK_OPTIONS[@]}" "${ov[@]}")
else
    pack=("$VDBPACK" pack "$BED" -o "$dir" --threads "$threads" "${seed_opt[@]}" "${PACK_OPTIONS[@]}" "${ov[@]}")
fi
echo "$me: $what on $(hostname): ${pack[*]}"
rc=0
"${pack[@]}" || rc=$?
if [ "$ANALYSIS" = separate ] && { [ "$rc" = 0 ] || [ "$rc" = 3 ] || [ "$rc" = 4 ]; }; then
    analyze=("$VDBPACK" analyze "$dir/bed.vdb" -j "$threads" "${ANALYZE_OPTIONS[@]}")
    echo "$me: $what: ${analyze[*]}"
    "${analyze[@]}" || exit $?
fi
exit "$rc"
EOF
} >"$array_script.tmp.$$"
mv -f -- "$array_script.tmp.$$" "$array_script"
chmod +x "$array_script"

# -- The aggregate job ---------------------------------------------------------------

if [ "$analysis" != none ]; then
    # A report of the mean when the runs have pictures to show.
    aggregate_options=()
    if [ "$analysis" = no-report ] || [[ " ${analyze_words[*]} " == *" --no-report "* ]]; then
        aggregate_options=(--no-report)
    fi
    {
        echo "#!/bin/bash"
        sbatch_common "$job_name-aggregate" 1 1G 00:30:00
        echo "#SBATCH --output=$out/logs/%x-%j.out"
        cat <<'EOF'
# Merge the runs of runs.tsv with vdbpack aggregate: the seeds of each set (one line of
# the sweep file) into aggregate/SET/, or into aggregate/ when there is one set, and a
# table of the sets, aggregate/sets.tsv. Written by tools/cluster/make-array.sh.
#   sbatch --dependency=afterany:JOBID aggregate.sbatch   after the array job JOBID
#   bash aggregate.sbatch [--partial]                     here, without Slurm
# It refuses while a run is missing or did not complete (naming them and the sbatch
# line that runs them again); --partial merges the completed runs of each set anyway.
set -euo pipefail
EOF
        printf 'TABLE=%q\n' "$table"
        printf 'VDBPACK=%q\n' "$vdbpack"
        printf 'OUT=%q\n' "$out"
        printf 'ARRAY_SCRIPT=%q\n' "$array_script"
        printf 'AGGREGATE_SCRIPT=%q\n' "$aggregate_script"
        printf 'AGGREGATE_OPTIONS=(%s)\n' "${aggregate_options[*]}"
        cat <<'EOF'

me=aggregate.sbatch
partial=0
case "${1:-}" in
"") ;;
--partial) partial=1 ;;
*) echo "$me: error: unknown argument '$1' (the only option is --partial)" >&2; exit 2 ;;
esac

json_string() { sed -n "s/^  \"$2\": \"\\(.*\\)\",\\{0,1\\}\$/\\1/p" "$1"; }
json_number() { sed -n "s/^  \"$2\": \\([-0-9.eE+]*\\),\\{0,1\\}\$/\\1/p" "$1"; }

# Each run's state, by set in table order.
sets=()
declare -A set_dirs=() set_overrides=() set_missing=()
bad=()
while IFS=$'\t' read -r index seed set overrides dir; do
    [[ $index == \#* ]] && continue
    if [ -z "${set_overrides[$set]+x}" ]; then sets+=("$set"); set_overrides[$set]=$overrides; fi
    state=""
    if [ ! -f "$dir/run.json" ]; then state="no run.json (not run yet, or stopped before writing)"
    else
        stopped=$(json_string "$dir/run.json" stopped)
        if [ "$stopped" != complete ]; then state="\"stopped\": \"$stopped\""
        else
            for f in summary.json radial.csv axial.csv; do
                [ -f "$dir/$f" ] || { state="no $f (the analysis did not finish)"; break; }
            done
        fi
    fi
    if [ -z "$state" ]; then set_dirs[$set]+="$dir"$'\t'
    else
        set_missing[$set]=1
        bad+=("$index")
        echo "$me: run $index (seed $seed, set $set, $dir): $state" >&2
    fi
done <"$TABLE"

if [ ${#bad[@]} -gt 0 ] && [ "$partial" = 0 ]; then
    list=$(IFS=,; echo "${bad[*]}")
    echo "$me: error: ${#bad[@]} run(s) did not complete; nothing merged. Run them again with" >&2
    echo "  sbatch --array=$list $ARRAY_SCRIPT" >&2
    echo "then this script again (or 'bash $AGGREGATE_SCRIPT --partial' to merge the completed runs)" >&2
    exit 1
fi

# One aggregate per set; a table of the sets.
mkdir -p "$OUT/aggregate"
summary="$OUT/aggregate/sets.tsv"
printf 'set\truns\tbulk_voidage\tbulk_voidage_stdev_across_runs\toverrides\tfolder\n' >"$summary.tmp.$$"
merged=0
for set in "${sets[@]}"; do
    IFS=$'\t' read -r -a dirs <<<"${set_dirs[$set]:-}"
    if [ ${#dirs[@]} -eq 0 ]; then
        echo "$me: set $set: no completed run; skipped" >&2
        continue
    fi
    if [ ${#sets[@]} -eq 1 ]; then dest="$OUT/aggregate"; else dest="$OUT/aggregate/$set"; fi
    "$VDBPACK" aggregate "${dirs[@]}" -o "$dest" -q "${AGGREGATE_OPTIONS[@]}"
    mean=$(json_number "$dest/summary.json" bulk_voidage)
    stdev=$(json_number "$dest/summary.json" bulk_voidage_stdev_across_runs)
    printf '%s\t%d\t%s\t%s\t%s\t%s\n' "$set" ${#dirs[@]} "${mean:-null}" "${stdev:-null}" "${set_overrides[$set]}" "$dest" >>"$summary.tmp.$$"
    figures="bulk voidage ${mean:-null} +/- ${stdev:-null}"
    [ -z "$mean" ] || [ -z "$stdev" ] || figures=$(LC_ALL=C printf 'bulk voidage %.4f +/- %.4f' "$mean" "$stdev")
    echo "$me: set $set: ${#dirs[@]} runs${set_missing[$set]:+ (not all: --partial)}, $figures (stdev across runs) -> $dest"
    merged=$((merged + 1))
done
mv -f "$summary.tmp.$$" "$summary"
[ "$merged" -gt 0 ] || { echo "$me: error: no completed run to merge" >&2; exit 1; }
echo "$me: wrote $summary"
EOF
    } >"$aggregate_script.tmp.$$"
    mv -f -- "$aggregate_script.tmp.$$" "$aggregate_script"
    chmod +x "$aggregate_script"
else
    rm -f -- "$aggregate_script"
fi

# -- Report, and submit --------------------------------------------------------------

plural() { if [ "$1" = 1 ]; then echo "1 $2"; else echo "$1 $2s"; fi; }
runs_text=$(plural "$n_runs" run)
if [ -n "$sweep_file" ] && [ "$n_seeds" -gt 0 ]; then runs_text+=" ($(plural "$n_seeds" seed) x $(plural "$n_sets" "sweep line"))"
elif [ "$n_seeds" -gt 0 ]; then runs_text+=" ($(plural "$n_seeds" seed))"
else runs_text+=" ($(plural "$n_sets" "sweep line"))"
fi
echo "$prog: $runs_text of $bed in $out"
echo "  run table   $table"
echo "  array job   $array_script (--array=$array_spec; per run $(plural "$cpus" core), $mem, $time_limit)"
if [ "$analysis" != none ]; then echo "  aggregate   $aggregate_script"
else echo "  aggregate   none (--no-analysis: there are no profiles to merge)"
fi

if [ "$submit" = 0 ]; then
    echo "submit with:"
    if [ "$analysis" != none ]; then
        echo "  jobid=\$(sbatch --parsable $array_script) && sbatch --dependency=afterany:\${jobid%%;*} $aggregate_script"
        echo "or run here, two runs at a time:"
        echo "  seq 0 $((n_runs - 1)) | xargs -P 2 -n 1 bash $array_script; bash $aggregate_script"
    else
        echo "  sbatch $array_script"
        echo "or run here, two runs at a time:"
        echo "  seq 0 $((n_runs - 1)) | xargs -P 2 -n 1 bash $array_script"
    fi
    exit 0
fi

command -v sbatch >/dev/null || die "--submit: no sbatch on PATH (the scripts are written; submit them on a Slurm login node)"
reply=$(sbatch --parsable "$array_script") || die "sbatch $array_script failed (exit $?): $reply"
jobid=${reply%%;*}
[[ $jobid =~ ^[0-9]+$ ]] || die "sbatch $array_script printed '$reply', not a job id"
echo "$prog: submitted array job $jobid ($(plural "$n_runs" run))"
if [ "$analysis" != none ]; then
    reply=$(sbatch --parsable "--dependency=afterany:$jobid" "$aggregate_script") ||
        die "sbatch $aggregate_script failed (exit $?): $reply; submit it yourself after job $jobid"
    echo "$prog: submitted aggregate job ${reply%%;*} (after job $jobid ends)"
fi
