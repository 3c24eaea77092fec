#!/usr/bin/env bash
# Integration test: a real one-node Slurm cluster on this machine runs a sharded sweep submitted
# through scripts/slurm_submit.sh.
#   bash tests/slurm/run_slurm_test.sh PATH/TO/reinit        (ctest -L slurm runs it)
# Round 1: a small sweep as a 4-task array plus the afterok merge; the merged map must equal the
#          unsplit `reinit sweep` bit for bit (everything but "run").
# Round 2: a longer sweep; one task's reinit is killed with SIGKILL mid-run; the merge must not
#          run; resubmitting must rerun only that shard (resuming from its journal) and give the
#          map of the unsplit run.
# Installs slurm-wlm and munge with apt-get when missing. Every daemon it starts is stopped by
# PID and its temp state removed on exit, pass or fail. "Slurm could not start" is a failure.
set -uo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
t_start=$(date +%s)
name="slurm_cluster"
checks=0
work=""

say() { echo "[$name $(( $(date +%s) - t_start ))s] $*"; }
pass() { checks=$((checks + 1)); say "ok: $*"; }
fail() {
  echo "[$name $(( $(date +%s) - t_start ))s] FAIL: $*"
  failed_reason="$*"
  exit 1
}
failed_reason=""
cluster_up=0

cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [ -n "$work" ] && [ -d "$work" ]; then
    if [ "$rc" -ne 0 ] && [ "$cluster_up" = 1 ]; then
      for f in "$work"/log/slurmctld.log "$work"/log/slurmd.log; do
        [ -f "$f" ] || continue
        echo "----- $f (last 25 lines) -----"; tail -n 25 "$f"
      done
    fi
    bash "$here/stop_cluster.sh" "$work" || rc=1
    [ ! -e "$work" ] || { echo "$name: could not remove $work"; rc=1; }
  fi
  local secs=$(( $(date +%s) - t_start ))
  if [ "$rc" -eq 0 ]; then
    echo "$name: PASS: $checks checks passed in ${secs}s (real Slurm ${slurm_version:-?}; daemons stopped, state removed)"
  else
    echo "$name: FAIL after ${secs}s: ${failed_reason:-exit status $rc}; $checks checks passed before it"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'failed_reason="interrupted"; exit 130' INT TERM

# ---- the binary and the tools ------------------------------------------------------------------
[ $# -ge 1 ] || fail "usage: run_slurm_test.sh PATH/TO/reinit"
reinit="$1"
[ -x "$reinit" ] || fail "reinit binary '$reinit' not found or not executable"
reinit="$(cd "$(dirname "$reinit")" && pwd)/$(basename "$reinit")"
py=/usr/bin/python3
[ -x "$py" ] || fail "/usr/bin/python3 is needed"

need_install=0
for exe in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo; do
  command -v "$exe" >/dev/null 2>&1 || need_install=1
done
if [ "$need_install" = 1 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  say "installing slurm-wlm and munge from Debian's archive"
  t0=$(date +%s)
  { $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
      $sudo apt-get install -y -qq --no-install-recommends slurm-wlm munge; } >/tmp/$name-apt.$$.log 2>&1 \
    || { tail -n 20 /tmp/$name-apt.$$.log; rm -f /tmp/$name-apt.$$.log;
         fail "Slurm could not start: apt-get install slurm-wlm munge failed"; }
  rm -f /tmp/$name-apt.$$.log
  say "installed in $(( $(date +%s) - t0 ))s"
fi
for exe in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo scancel; do
  command -v "$exe" >/dev/null 2>&1 || fail "Slurm could not start: $exe missing after install"
done

# ---- the cluster -------------------------------------------------------------------------------
work="$(mktemp -d "${TMPDIR:-/tmp}/reinit-slurm.XXXXXX")" || fail "mktemp failed"
say "starting munged, slurmctld, slurmd in $work"
bash "$here/start_cluster.sh" "$work" 60 >/dev/null \
  || fail "Slurm could not start (daemon logs above)"
# shellcheck disable=SC1091
source "$work/env"
cluster_up=1
slurm_version="$(sinfo -V 2>/dev/null | awk '{ print $2 }')"
pass "one-node cluster up: $(sinfo -h -o '%P %D %T %c' | head -n 1)"

submit=(bash "$root/scripts/slurm_submit.sh" --reinit "$reinit" -n 4 -p debug -t 00:05:00 -C 1 -m 256M)

# wait_gone TIMEOUT ID...: wait until none of the jobs is pending, running or completing
wait_gone() {
  local timeout="$1"; shift
  local ids; ids="$(IFS=,; echo "$*")"
  local deadline=$(( $(date +%s) + timeout ))
  while [ -n "$(squeue -h -j "$ids" -o %i 2>/dev/null)" ]; do
    [ "$(date +%s)" -lt "$deadline" ] || { squeue; fail "jobs $ids not done within ${timeout}s"; }
    sleep 0.5
  done
}
# states ID: the JobState of every record of job ID (one per array task), sorted and unique
states() {
  scontrol -o show job "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort | uniq -c \
    | awk '{ printf "%s%s:%s", sep, $2, $1; sep = " " }'
}
show_logs() { for f in "$1"/logs/*; do echo "----- $f"; tail -n 15 "$f"; done; }

# ---- round 1: 4 tasks + merge == the unsplit run -----------------------------------------------
r1="$work/round1"
mkdir -p "$r1"
cfg1="$here/sweep_small.json"
t0=$(date +%s)
"${submit[@]}" -c "$cfg1" -o "$r1/out" >"$r1/submit.log" 2>&1 || { cat "$r1/submit.log"; fail "submit failed"; }
sed 's/^/    /' "$r1/submit.log"
# shellcheck disable=SC1091
source "$r1/out/jobs/last.env"
[ "$TASKS" = "0-3" ] || fail "round 1 submitted tasks '$TASKS', expected 0-3"
wait_gone 120 "$ARRAY_JOB_ID" "$MERGE_JOB_ID"
say "round 1: array $ARRAY_JOB_ID [$(states "$ARRAY_JOB_ID")] merge $MERGE_JOB_ID [$(states "$MERGE_JOB_ID")] in $(( $(date +%s) - t0 ))s"
[ "$(states "$ARRAY_JOB_ID")" = "COMPLETED:4" ] || { show_logs "$r1/out"; fail "not all 4 array tasks COMPLETED"; }
[ "$(states "$MERGE_JOB_ID")" = "COMPLETED:1" ] || { show_logs "$r1/out"; fail "merge job did not complete"; }
pass "4-task array and afterok merge completed"
[ -f "$MAP" ] || fail "no merged map at $MAP"
# the reference: the unsplit run of the very file the shards ran (the map records its path)
say "round 1: unsplit reference run of $(basename "$cfg1")"
"$reinit" sweep "$r1/out/sweep.json" -o "$r1/unsplit.json" >"$r1/unsplit.log" 2>&1 \
  || { cat "$r1/unsplit.log"; fail "unsplit reinit sweep failed"; }
"$py" "$here/compare_maps.py" "$MAP" "$r1/unsplit.json" || fail "round 1: merged map differs from the unsplit run"
pass "round 1: merged map == unsplit map (bitwise, all but \"run\")"
# each shard ran with OMP_NUM_THREADS from the allocation (-C 1; the machine has $(nproc) CPUs)
threads="$("$py" -c '
import json, sys
print(" ".join(str(json.load(open(p)).get("run", {}).get("threads")) for p in sys.argv[1:]))' "$r1"/out/shards/shard-*-of-4.json)"
[ "$threads" = "1 1 1 1" ] || fail "shards ran with threads '$threads', expected 1 each (cpus-per-task)"
pass "each shard ran with 1 thread (cpus-per-task 1)"
"${submit[@]}" -c "$cfg1" -o "$r1/out" >"$r1/resubmit.log" 2>&1 || { cat "$r1/resubmit.log"; fail "resubmit failed"; }
grep -q "nothing to do" "$r1/resubmit.log" || { cat "$r1/resubmit.log"; fail "resubmitting a finished sweep submitted jobs"; }
pass "resubmitting a finished sweep submits nothing"

# ---- round 2: kill one task mid-run, resubmit -------------------------------------------------
r2="$work/round2"
mkdir -p "$r2"
cfg2="$here/sweep_long.json"
t0=$(date +%s)
"${submit[@]}" -c "$cfg2" -o "$r2/out" >"$r2/submit.log" 2>&1 || { cat "$r2/submit.log"; fail "submit failed"; }
sed 's/^/    /' "$r2/submit.log"
# shellcheck disable=SC1091
source "$r2/out/jobs/last.env"
array2="$ARRAY_JOB_ID" merge2="$MERGE_JOB_ID"
victim=0
journal="$r2/out/shards/shard-$victim-of-4.json.journal"
shard_out="$r2/out/shards/shard-$victim-of-4.json"
# wait until task 0 runs and its journal (a header line, then one line per finished cell) holds two cells
deadline=$(( $(date +%s) + 90 ))
while :; do
  [ "$(date +%s)" -lt "$deadline" ] || { squeue; show_logs "$r2/out"; fail "task $victim never got going"; }
  [ ! -f "$shard_out" ] || fail "task $victim finished before it could be killed: make sweep_long.json longer"
  if [ -f "$journal" ] && [ "$(wc -l < "$journal")" -ge 3 ]; then break; fi
  sleep 0.2
done
task_job="$(scontrol -o show job "${array2}_$victim" | grep -o '^JobId=[0-9]*' | cut -d= -f2)"
[ -n "$task_job" ] || fail "no job id for task ${array2}_$victim"
pid=""
for p in $(scontrol listpids "$task_job" 2>/dev/null | awk 'NR > 1 { print $1 }'); do
  case "$(tr '\0' ' ' < "/proc/$p/cmdline" 2>/dev/null)" in
    *"$reinit sweep "*) pid="$p"; break ;;
  esac
done
[ -n "$pid" ] || fail "could not find the reinit process of task ${array2}_$victim (job $task_job)"
lines_at_kill="$(wc -l < "$journal")"
kill -KILL "$pid"
say "round 2: killed reinit (pid $pid) of task ${array2}_$victim with SIGKILL, journal at $lines_at_kill lines"
wait_gone 150 "$array2" "$merge2"
say "round 2: array $array2 [$(states "$array2")] merge $merge2 [$(states "$merge2")] in $(( $(date +%s) - t0 ))s"
scontrol -o show job "$task_job" | grep -q 'JobState=FAILED' || fail "killed task is not FAILED: $(states "$task_job")"
[ "$(states "$array2")" = "COMPLETED:3 FAILED:1" ] || fail "expected 3 COMPLETED + 1 FAILED tasks"
[ ! -f "$MAP" ] || fail "a map was written although a task failed"
[ ! -f "$shard_out" ] || fail "the killed shard wrote its output"
[ -s "$journal" ] || fail "the killed shard left no journal"
pass "killed task FAILED, the others COMPLETED, no merge ran (merge job: $(states "$merge2"))"

t0=$(date +%s)
"${submit[@]}" -c "$cfg2" -o "$r2/out" >"$r2/resubmit.log" 2>&1 || { cat "$r2/resubmit.log"; fail "resubmit failed"; }
sed 's/^/    /' "$r2/resubmit.log"
# shellcheck disable=SC1091
source "$r2/out/jobs/last.env"
[ "$TASKS" = "$victim" ] || fail "resubmission ran tasks '$TASKS', expected only $victim"
pass "resubmission reran only shard $victim"
wait_gone 120 "$ARRAY_JOB_ID" "$MERGE_JOB_ID"
say "round 2 resubmitted: array $ARRAY_JOB_ID [$(states "$ARRAY_JOB_ID")] merge $MERGE_JOB_ID [$(states "$MERGE_JOB_ID")] in $(( $(date +%s) - t0 ))s"
[ "$(states "$ARRAY_JOB_ID")" = "COMPLETED:1" ] || { show_logs "$r2/out"; fail "resubmitted task did not complete"; }
[ "$(states "$MERGE_JOB_ID")" = "COMPLETED:1" ] || { show_logs "$r2/out"; fail "merge job did not complete"; }
[ -f "$MAP" ] || fail "no merged map at $MAP"
tail -n 2 "$r2/out/logs/shard-$victim.$ARRAY_JOB_ID.out" 2>/dev/null | sed 's/^/    task log: /'
resumed="$("$py" -c 'import json,sys; print(json.load(open(sys.argv[1]))["run"]["cells_resumed"])' "$shard_out" 2>/dev/null)"
[ -n "$resumed" ] && [ "$resumed" -ge $((lines_at_kill - 1)) ] && [ "$resumed" -gt 0 ] \
  || fail "the rerun of shard $victim resumed '${resumed}' cells; its journal held $((lines_at_kill - 1)) at the kill"
pass "the rerun of shard $victim resumed $resumed cells from its journal"
say "round 2: unsplit reference run of $(basename "$cfg2")"
"$reinit" sweep "$r2/out/sweep.json" -o "$r2/unsplit.json" >"$r2/unsplit.log" 2>&1 \
  || { cat "$r2/unsplit.log"; fail "unsplit reinit sweep failed"; }
"$py" "$here/compare_maps.py" "$MAP" "$r2/unsplit.json" || fail "round 2: merged map differs from the unsplit run"
pass "round 2: map after kill + resubmit == unsplit map (bitwise, all but \"run\")"

# ---- round 3: a critical curve and an MFPT run, each in shards + merge == unsplit --------------
for kind in critical mfpt; do
  r3="$work/round3-$kind"
  mkdir -p "$r3"
  cfg3="$here/${kind}_small.json"
  t0=$(date +%s)
  "${submit[@]}" -c "$cfg3" -n 3 -o "$r3/out" >"$r3/submit.log" 2>&1 || { cat "$r3/submit.log"; fail "$kind submit failed"; }
  sed 's/^/    /' "$r3/submit.log"
  grep -q "slurm_submit: $kind " "$r3/submit.log" || fail "$kind config not submitted as reinit $kind"
  # shellcheck disable=SC1091
  source "$r3/out/jobs/last.env"
  [ "$COMMAND" = "$kind" ] && [ "$TASKS" = "0-2" ] || fail "$kind: submitted '$COMMAND' tasks '$TASKS', expected $kind 0-2"
  wait_gone 150 "$ARRAY_JOB_ID" "$MERGE_JOB_ID"
  say "round 3 ($kind): array $ARRAY_JOB_ID [$(states "$ARRAY_JOB_ID")] merge $MERGE_JOB_ID [$(states "$MERGE_JOB_ID")] in $(( $(date +%s) - t0 ))s"
  [ "$(states "$ARRAY_JOB_ID")" = "COMPLETED:3" ] || { show_logs "$r3/out"; fail "$kind: not all 3 tasks COMPLETED"; }
  [ "$(states "$MERGE_JOB_ID")" = "COMPLETED:1" ] || { show_logs "$r3/out"; fail "$kind: merge job did not complete"; }
  [ -f "$MAP" ] || fail "$kind: no merged result at $MAP"
  "$reinit" "$kind" "$r3/out/$kind.json" -o "$r3/unsplit.json" >"$r3/unsplit.log" 2>&1 \
    || { cat "$r3/unsplit.log"; fail "unsplit reinit $kind failed"; }
  "$py" "$here/compare_maps.py" "$MAP" "$r3/unsplit.json" || fail "round 3: merged $kind differs from the unsplit run"
  "${submit[@]}" -c "$cfg3" -n 3 -o "$r3/out" >"$r3/resubmit.log" 2>&1 || { cat "$r3/resubmit.log"; fail "$kind resubmit failed"; }
  grep -q "nothing to do" "$r3/resubmit.log" || { cat "$r3/resubmit.log"; fail "resubmitting a finished $kind run submitted jobs"; }
  pass "round 3: $kind in 3 array tasks + merge == unsplit (bitwise, all but \"run\"); a resubmission submits nothing"
done
exit 0
