#!/usr/bin/env bash
# Stop the cluster that start_cluster.sh started in STATE_DIR and remove STATE_DIR.
#   tests/slurm/stop_cluster.sh STATE_DIR [--keep]
# Cancels the cluster's jobs and waits for them to end, then stops slurmd, slurmctld and munged
# by the PIDs recorded in STATE_DIR/pids (SIGTERM, then SIGKILL after 10 s). Only a PID whose
# process is still the daemon that was started is signalled. --keep leaves STATE_DIR in place.
# Safe to run twice, or after a start that failed half-way.
set -uo pipefail

state="${1:?usage: stop_cluster.sh STATE_DIR [--keep]}"
keep="${2:-}"
[ -d "$state" ] || exit 0
state="$(cd "$state" && pwd)"
if [ ! -e "$state/.reinit-slurm-test" ]; then
  echo "stop_cluster: $state was not made by start_cluster.sh; leaving it alone" >&2
  exit 1
fi
log() { echo "stop_cluster: $*" >&2; }

# is PID still the daemon NAME we started? (its command line names NAME and this STATE_DIR)
ours() {
  local pid="$1" name="$2" cmd
  [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null || return 1
  cmd="$(tr '\0' ' ' < "/proc/$pid/cmdline" 2>/dev/null)" || return 1
  case "$cmd" in
    *"$name"*"$state/"*) return 0 ;;
  esac
  return 1
}
pid_of() { cat "$state/pids/$1" 2>/dev/null || true; }

# 1. jobs: cancel them while slurmctld and slurmd are up, so their processes end with them
if [ -f "$state/slurm.conf" ] && ours "$(pid_of slurmctld)" slurmctld; then
  export SLURM_CONF="$state/slurm.conf"
  if [ -n "$(squeue -h -o %i 2>/dev/null)" ]; then
    log "cancelling remaining jobs"
    scancel --user="$(id -un)" 2>/dev/null || true
    for _ in $(seq 1 60); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.25
    done
  fi
fi

# 2. daemons, in reverse order of start
for name in slurmd slurmctld munged; do
  pid="$(pid_of "$name")"
  ours "$pid" "$name" || continue
  kill -TERM "$pid" 2>/dev/null || true
  for _ in $(seq 1 40); do
    ours "$pid" "$name" || break
    sleep 0.25
  done
  if ours "$pid" "$name"; then
    log "$name (pid $pid) ignored SIGTERM; sending SIGKILL"
    kill -KILL "$pid" 2>/dev/null || true
    sleep 0.2
  fi
  # reap it if it is our child (it is not, when started by another shell)
  wait "$pid" 2>/dev/null || true
  log "stopped $name (pid $pid)"
done

# 3. anything still running from STATE_DIR (a job's process that outlived its slurmstepd)
for d in /proc/[0-9]*; do
  pid="${d#/proc/}"
  [ "$pid" != "$$" ] || continue
  cmd="$(tr '\0' ' ' < "$d/cmdline" 2>/dev/null)" || continue
  case "$cmd" in
    *stop_cluster.sh*|*run_slurm_test.sh*) ;;
    *"$state/"*) log "stopping leftover pid $pid: $cmd"; kill -KILL "$pid" 2>/dev/null || true ;;
  esac
done

if [ "$keep" != "--keep" ]; then
  rm -rf "$state"
  log "removed $state"
fi
exit 0
