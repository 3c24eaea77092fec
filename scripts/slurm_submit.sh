#!/usr/bin/env bash
# Submit a reinit batch run to Slurm: a sweep (plain, sampled or adaptive), a critical curve or
# an MFPT run. One job array (task I runs `reinit COMMAND --shard auto/N`, shard I of N) and a
# merge job that waits for the whole array (afterok) and writes the whole result.
# Re-running the same command after some tasks died submits only the unfinished shards (each
# resumes from its journal) and a new merge job. See docs/cluster.md.
set -euo pipefail

usage() {
  cat <<'EOF'
usage: scripts/slurm_submit.sh -c CONFIG.json -n N -o OUT_DIR [options] [-- SBATCH_ARGS...]

  -c, --config FILE        the config (copied to OUT_DIR/COMMAND.json at the first submission)
      --command C          sweep, critical or mfpt (default: from the config: "realisations"
                           makes it mfpt, an axis with "critical": true critical, else sweep)
  -n, --shards N           number of shards = array tasks; task I runs cells (points,
                           realisations) with index % N == I
  -o, --out DIR            output directory, on a file system the compute nodes share
  -p, --partition NAME     sbatch --partition (default: the cluster's default partition)
  -t, --time T             per-task time limit, sbatch --time format (default: partition's)
  -C, --cpus-per-task C    CPUs per task = OMP_NUM_THREADS of each shard (default 1)
  -m, --mem M              memory per task, sbatch --mem format, e.g. 2G (default: cluster's)
      --merge-time T       time limit of the merge job (default 00:30:00)
      --reinit PATH        reinit binary as seen from the nodes (default: $REINIT, else
                           `reinit` on PATH, else build/release/reinit of this checkout)
  -J, --job-name NAME      job name (default: reinit-<config name>)
      --max-running K      run at most K array tasks at once (--array=...%K)
      --csv                the merge also writes OUT_DIR/RESULT.csv (one row per cell)
      --estimate           print the cell count and the estimated wall time of one task
                           (`reinit COMMAND --dry-run --shard 0/N -j C`, a few seconds here),
                           write and submit nothing
      --sbatch-arg ARG     one extra sbatch argument for both jobs (repeatable);
                           everything after `--` is passed the same way
      --dry-run            print the sbatch commands it would run and the paths, write and
                           submit nothing (OUT_DIR is neither created nor changed)
  -h, --help               this text

The whole result is OUT_DIR/map.json (sweep), curve.json (critical) or report.json (mfpt).
A shard is finished when OUT_DIR/shards/shard-I-of-N.json exists and parses as the command's
output (a survival map, a critical curve, an MFPT report).
Prints the job ids and the output paths; also writes them to OUT_DIR/jobs/last.env (not with
--dry-run or --estimate).
Exit status: 0 submitted (or nothing left to do), 2 bad arguments, 1 sbatch failed.
EOF
}

die() { echo "slurm_submit: error: $1" >&2; exit "${2:-2}"; }
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

config="" command="" shards="" out="" partition="" time_limit="" cpus=1 mem="" merge_time="00:30:00"
reinit="${REINIT:-}" job_name="" max_running="" dry_run=0 csv=0 estimate=0
extra=()
need() { [ $# -ge 2 ] && [ -n "$2" ] || die "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case "$1" in
    -c|--config)        need "$@"; config="$2"; shift 2 ;;
    -n|--shards)        need "$@"; shards="$2"; shift 2 ;;
    --command)          need "$@"; command="$2"; shift 2 ;;
    -o|--out)           need "$@"; out="$2"; shift 2 ;;
    -p|--partition)     need "$@"; partition="$2"; shift 2 ;;
    -t|--time)          need "$@"; time_limit="$2"; shift 2 ;;
    -C|--cpus-per-task) need "$@"; cpus="$2"; shift 2 ;;
    -m|--mem)           need "$@"; mem="$2"; shift 2 ;;
    --merge-time)       need "$@"; merge_time="$2"; shift 2 ;;
    --reinit)           need "$@"; reinit="$2"; shift 2 ;;
    -J|--job-name)      need "$@"; job_name="$2"; shift 2 ;;
    --max-running)      need "$@"; max_running="$2"; shift 2 ;;
    --sbatch-arg)       need "$@"; extra+=("$2"); shift 2 ;;
    --dry-run)          dry_run=1; shift ;;
    --csv)              csv=1; shift ;;
    --estimate)         estimate=1; shift ;;
    -h|--help)          usage; exit 0 ;;
    --)                 shift; extra+=("$@"); break ;;
    *)                  usage >&2; die "unknown argument '$1'" ;;
  esac
done

# ---- check the arguments --------------------------------------------------------------------
[ -n "$config" ] || { usage >&2; die "--config is required"; }
[ -n "$shards" ] || { usage >&2; die "--shards is required"; }
[ -n "$out" ]    || { usage >&2; die "--out is required"; }
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "--shards must be a positive integer, not '$shards'"
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || die "--cpus-per-task must be a positive integer, not '$cpus'"
[ -z "$max_running" ] || [[ "$max_running" =~ ^[1-9][0-9]*$ ]] \
  || die "--max-running must be a positive integer, not '$max_running'"
[ -f "$config" ] || die "config '$config' not found"
py=/usr/bin/python3
[ -x "$py" ] || py="$(command -v python3 || true)"
[ -n "$py" ] || die "python3 is needed to check JSON files"
"$py" -c 'import json,sys; json.load(open(sys.argv[1]))' "$config" 2>/dev/null \
  || die "config '$config' is not valid JSON"
if [ -z "$command" ]; then
  command="$("$py" - "$config" <<'EOF'
import json, sys
c = json.load(open(sys.argv[1]))
axes = c.get("axes", []) if isinstance(c, dict) else []
if isinstance(c, dict) and "realisations" in c:
    print("mfpt")
elif any(isinstance(a, dict) and a.get("critical") is True for a in axes):
    print("critical")
else:
    print("sweep")
EOF
)"
fi
case "$command" in
  sweep)    result=map;    format="reinit-survival-map" ;;
  critical) result=curve;  format="reinit-critical-curve" ;;
  mfpt)     result=report; format="reinit-mfpt" ;;
  *)        die "--command must be sweep, critical or mfpt, not '$command'" ;;
esac

if [ -z "$reinit" ]; then
  if command -v reinit >/dev/null 2>&1; then reinit="$(command -v reinit)"
  elif [ -x "$here/build/release/reinit" ]; then reinit="$here/build/release/reinit"
  else die "no reinit binary: pass --reinit PATH (or set REINIT)"
  fi
fi
[ -x "$reinit" ] || die "reinit binary '$reinit' is not executable"
reinit="$(cd "$(dirname "$reinit")" && pwd)/$(basename "$reinit")"
if [ "$estimate" = 1 ]; then
  echo "slurm_submit: one task of $shards, with $cpus thread(s):"
  exec "$reinit" "$command" "$config" --dry-run --shard "0/$shards" --threads "$cpus"
fi
[ "$dry_run" = 1 ] || command -v sbatch >/dev/null 2>&1 || die "sbatch not found: is this a Slurm login node?"

# --dry-run writes nothing: OUT_DIR and its files are only read (if they exist) and named
abs_path() {  # absolute path of $1 without creating it: the nearest existing ancestor + the rest
  local p="${1%/}" rest=""
  [ -n "$p" ] || p=/
  while [ ! -d "$p" ]; do
    rest="/$(basename "$p")$rest"
    p="$(dirname "$p")"
  done
  p="$(cd "$p" && pwd)"
  echo "${p%/}$rest"
}
if [ "$dry_run" = 1 ]; then
  out="$(abs_path "$out")"
  [ -d "$out" ] || echo "slurm_submit: dry run: would create $out (shards/, logs/, jobs/)" >&2
else
  mkdir -p "$out"
  out="$(cd "$out" && pwd)"
  mkdir -p "$out/shards" "$out/logs" "$out/jobs"
fi
[ -n "$job_name" ] || job_name="reinit-$(basename "$config" .json)"

# ---- the output directory belongs to one config, one command and one N -----------------------
copy="$out/$command.json"
for other in sweep critical mfpt; do
  [ "$other" = "$command" ] || [ ! -f "$out/$other.json" ] \
    || die "$out already holds a $other run ($other.json); use a new --out for a $command run"
done
if [ -f "$copy" ]; then
  cmp -s "$config" "$copy" || die "$out already holds a different $command config ($command.json);
  use a new --out, or remove $out to start over"
elif [ "$dry_run" = 1 ]; then
  echo "slurm_submit: dry run: would copy $config to $copy" >&2
else
  cp "$config" "$copy.tmp" && mv "$copy.tmp" "$copy"
fi
if [ -f "$out/jobs/shards" ]; then
  old_n="$(cat "$out/jobs/shards")"
  [ "$old_n" = "$shards" ] || die "$out was split into $old_n shards, not $shards; pass -n $old_n,
  or use a new --out"
elif [ "$dry_run" = 1 ]; then
  echo "slurm_submit: dry run: would record $shards shards in $out/jobs/shards" >&2
else
  echo "$shards" > "$out/jobs/shards"
fi

# ---- jobs of an earlier submission still queued or running? ----------------------------------
if [ "$dry_run" = 0 ] && [ -f "$out/jobs/last.env" ]; then
  # shellcheck disable=SC1091
  prev_array="$(sed -n 's/^ARRAY_JOB_ID=//p' "$out/jobs/last.env")"
  prev_merge="$(sed -n 's/^MERGE_JOB_ID=//p' "$out/jobs/last.env")"
  live=()
  for id in $prev_array $prev_merge; do
    [ -n "$id" ] && [ "$id" != none ] || continue
    while read -r jid st reason; do
      [ -n "$jid" ] || continue
      if [ "$id" = "$prev_merge" ] && [ "$st" = PENDING ] && [ "$reason" = DependencyNeverSatisfied ]; then
        echo "slurm_submit: cancelling the old merge job $id (its array did not finish)" >&2
        scancel "$id" 2>/dev/null || true
        continue
      fi
      live+=("$jid($st)")
    done < <(squeue -h -j "$id" -o '%i %T %r' 2>/dev/null || true)
  done
  [ ${#live[@]} -eq 0 ] || die "jobs of the previous submission are still queued or running:
  ${live[*]}; wait for them or scancel them, then submit again" 1
fi

# ---- which shards are finished? -------------------------------------------------------------
shard_file() { echo "$out/shards/shard-$1-of-$shards.json"; }
mapfile -t todo < <("$py" - "$out/shards" "$shards" "$format" <<'EOF'
import json, os, sys
d, n, form = sys.argv[1], int(sys.argv[2]), sys.argv[3]
for i in range(n):
    try:
        with open(os.path.join(d, "shard-%d-of-%d.json" % (i, n))) as f:
            m = json.load(f)
        if isinstance(m, dict) and form in (m.get("format"), m.get("kind")):
            continue
    except (OSError, ValueError):
        pass
    print(i)
EOF
)
# compress 0 1 2 5 7 8 into 0-2,5,7-8
ranges() {
  local spec="" start="" prev=""
  for i in "$@"; do
    if [ -z "$start" ]; then start=$i; prev=$i
    elif [ "$i" -eq $((prev + 1)) ]; then prev=$i
    else spec+="${spec:+,}$start$([ "$start" = "$prev" ] || echo "-$prev")"; start=$i; prev=$i
    fi
  done
  [ -z "$start" ] || spec+="${spec:+,}$start$([ "$start" = "$prev" ] || echo "-$prev")"
  echo "$spec"
}
map="$out/$result.json"
finished=$((shards - ${#todo[@]}))
echo "slurm_submit: $command $copy in $shards shards: $finished finished, ${#todo[@]} to run"
if [ ${#todo[@]} -eq 0 ] && [ -f "$map" ]; then
  echo "slurm_submit: nothing to do; the $result is $map"
  exit 0
fi

# ---- the job scripts -------------------------------------------------------------------------
q() { printf '%q' "$1"; }
if [ "$dry_run" = 1 ]; then
  echo "slurm_submit: dry run: would write $out/jobs/shard.sbatch and $out/jobs/merge.sbatch" >&2
else
cat > "$out/jobs/shard.sbatch" <<EOF
#!/bin/bash
# written by scripts/slurm_submit.sh: array task I runs shard I of $shards (--shard auto/$shards
# reads I from SLURM_ARRAY_TASK_ID, also when a rerun submits only some tasks)
set -euo pipefail
i="\${SLURM_ARRAY_TASK_ID:?not run as a Slurm array task}"
export OMP_NUM_THREADS="\${SLURM_CPUS_PER_TASK:-1}"
echo "reinit: shard \$i/$shards, job \${SLURM_ARRAY_JOB_ID:-?}_\$i on \$(hostname -s), OMP_NUM_THREADS=\$OMP_NUM_THREADS" >&2
exec $(q "$reinit") $command $(q "$copy") -o $(q "$out/shards")/shard-"\$i"-of-$shards.json --shard auto/$shards
EOF
cat > "$out/jobs/merge.sbatch" <<EOF
#!/bin/bash
# written by scripts/slurm_submit.sh: merges the $shards shards into the $result
set -euo pipefail
shards=()
for ((i = 0; i < $shards; i++)); do shards+=($(q "$out/shards")/shard-"\$i"-of-$shards.json); done
echo "reinit: merging $shards shards into $(q "$map")" >&2
exec $(q "$reinit") merge -o $(q "$map")$([ "$csv" = 0 ] || echo " --csv $(q "$out/$result.csv")") "\${shards[@]}"
EOF
chmod +x "$out/jobs/shard.sbatch" "$out/jobs/merge.sbatch"
fi

common=(--parsable --chdir="$out")
[ -z "$partition" ] || common+=(--partition="$partition")
[ -z "$mem" ] || common+=(--mem="$mem")

submit() {  # prints the job id
  if [ "$dry_run" = 1 ]; then
    echo "slurm_submit: would run: sbatch $*" >&2
    echo "DRYRUN"
    return 0
  fi
  local r
  r="$(sbatch "$@")" || return 1
  echo "${r%%;*}"
}

array_id=none
if [ ${#todo[@]} -gt 0 ]; then
  spec="$(ranges "${todo[@]}")"
  [ -z "$max_running" ] || spec+="%$max_running"
  array_args=("${common[@]}" --job-name="$job_name" --array="$spec" --nodes=1 --ntasks=1
              --cpus-per-task="$cpus" --output="$out/logs/shard-%a.%A.out")
  [ -z "$time_limit" ] || array_args+=(--time="$time_limit")
  array_args+=("${extra[@]}")   # last, so that they override ours
  array_id="$(submit "${array_args[@]}" "$out/jobs/shard.sbatch")" || die "sbatch of the array failed" 1
fi

merge_args=("${common[@]}" --job-name="$job_name-merge" --nodes=1 --ntasks=1 --cpus-per-task=1
            --time="$merge_time" --output="$out/logs/merge.%j.out")
[ "$array_id" = none ] || merge_args+=(--dependency="afterok:$array_id" --kill-on-invalid-dep=yes)
merge_args+=("${extra[@]}")
merge_id="$(submit "${merge_args[@]}" "$out/jobs/merge.sbatch")" || {
  [ "$array_id" = none ] || echo "slurm_submit: the array $array_id was submitted; its shards stay on disk" >&2
  die "sbatch of the merge job failed; submit again once the array has finished" 1
}

if [ "$dry_run" = 0 ]; then
  {
    echo "ARRAY_JOB_ID=$array_id"
    echo "MERGE_JOB_ID=$merge_id"
    echo "TASKS=${spec:-}"
    echo "MAP=$map"
    echo "COMMAND=$command"
  } > "$out/jobs/last.env"
  echo "$(date -u +%FT%TZ) array=$array_id tasks=${spec:-} merge=$merge_id" >> "$out/jobs/history"
fi

if [ "$array_id" != none ]; then
  echo "array job:  $array_id  tasks $spec  (-c $cpus => OMP_NUM_THREADS=$cpus each)"
  echo "            logs   $out/logs/shard-<I>.$array_id.out"
fi
echo "merge job:  $merge_id  $([ "$array_id" = none ] && echo "(all shards finished)" || echo "after $array_id succeeds (afterok)")"
echo "            log    $out/logs/merge.$merge_id.out"
echo "shards:     $out/shards/shard-<I>-of-$shards.json (+ .journal while running)"
echo "$(printf '%-11s' "$result:") $map"
[ "$dry_run" = 1 ] || echo "check:      squeue -j $([ "$array_id" = none ] || echo "$array_id,")$merge_id; resubmit the same command if a task fails"
