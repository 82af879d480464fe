#!/usr/bin/env bash
# A one-node Slurm on this machine, for crushlab's tests of `--executor slurm` (docs/calibration.md,
# "Running on a cluster"). Debian 12's slurm-wlm and munge (tools/install-deps.sh --slurm); nothing is
# installed or started system-wide: every file is under DIR.
#   tools/slurm-local.sh start DIR [OWNER_PID]   munge key, munged, slurm.conf for this host, slurmctld, slurmd;
#                                                waits until the node takes jobs; writes DIR/env (source it:
#                                                SLURM_CONF). With OWNER_PID, a watcher stops the daemons when
#                                                that process ends, however it ends.
#   tools/slurm-local.sh stop DIR                stops the daemons started in DIR (idempotent)
# The node: this host as NodeName, NodeAddr=127.0.0.1, its cores and memory; proctrack/linuxproc, task/none,
# no cgroups, no accounting database; memory limits enforced by jobacct_gather/linux with OverMemoryKill
# (sampled every second). Ports: two free ones between 20000 and 60000, picked at start.
set -euo pipefail

usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -ge 2 ] || usage
action=$1
dir=$2
owner=${3:-}

# A daemon's pid from its pid file, if it is alive.
alive_pid() { local f=$1; [ -s "$f" ] && kill -0 "$(cat "$f")" 2>/dev/null && cat "$f"; }

stop() {
  local d=$1 name pid p comm environ
  # Jobs first, while slurmctld still answers: cancelled jobs get SIGTERM (their runs checkpoint).
  if [ -n "$(alive_pid "$d/run/slurmctld.pid" || true)" ]; then
    SLURM_CONF="$d/slurm.conf" scancel --full --quiet --user="$(id -un)" 2>/dev/null || true
    for _ in $(seq 40); do
      [ -z "$(SLURM_CONF="$d/slurm.conf" squeue -h -o %i 2>/dev/null || true)" ] && break
      sleep 1
    done
  fi
  for name in slurmd slurmctld munged; do
    pid=$(alive_pid "$d/run/$name.pid" || true)
    [ -n "$pid" ] || continue
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  # Whatever of the jobs is left (slurmstepd and the job's processes, started by this cluster's slurmd: their
  # environment names its slurm.conf; job processes also carry SLURM_JOB_ID).
  if [ -f "$d/slurm.conf" ]; then
    for p in /proc/[0-9]*; do
      pid=${p#/proc/}
      [ "$pid" = "$$" ] && continue
      environ=$( { tr '\0' '\n' < "$p/environ"; } 2>/dev/null || true)
      grep -qx "SLURM_CONF=$d/slurm.conf" <<< "$environ" || continue
      comm=$( { cat "$p/comm"; } 2>/dev/null || true)
      if [ "$comm" = slurmstepd ] || grep -q '^SLURM_JOB_ID=' <<< "$environ"; then kill -KILL "$pid" 2>/dev/null || true; fi
    done
  fi
  pid=$(alive_pid "$d/run/watcher.pid" || true)
  if [ -n "$pid" ] && [ "$pid" != "$$" ] && [ "$pid" != "${BASHPID:-$$}" ]; then kill -TERM "$pid" 2>/dev/null || true; fi
  return 0
}

free_port() {  # free_port EXCLUDE: a TCP port nothing listens on
  local p
  for _ in $(seq 200); do
    p=$((20000 + RANDOM % 40000))
    [ "$p" = "${1:-}" ] && continue
    if ! ss -Htln "sport = :$p" 2>/dev/null | grep -q .; then echo "$p"; return; fi
  done
  echo "slurm-local: no free port found" >&2; exit 1
}

start() {
  local d
  mkdir -p "$dir"
  d=$(cd "$dir" && pwd)
  for exe in munged slurmctld slurmd sbatch squeue scontrol scancel; do
    command -v "$exe" >/dev/null 2>&1 || [ -x "/usr/sbin/$exe" ] || {
      echo "slurm-local: $exe is missing: run tools/install-deps.sh --slurm (Debian's slurm-wlm and munge)" >&2; exit 1; }
  done
  stop "$d"
  rm -rf "$d/munge" "$d/state" "$d/spool" "$d/log" "$d/run"
  mkdir -p "$d/munge" "$d/state" "$d/spool" "$d/log" "$d/run"
  chmod 700 "$d/munge"

  # munge: its own key, socket, pid and log; --force because this may run as root in a container.
  dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 status=none
  chmod 600 "$d/munge/munge.key"
  /usr/sbin/munged --force --key-file="$d/munge/munge.key" --socket="$d/munge/munge.socket" \
    --pid-file="$d/run/munged.pid" --log-file="$d/log/munged.log" --seed-file="$d/munge/munge.seed"
  for _ in $(seq 50); do [ -S "$d/munge/munge.socket" ] && break; sleep 0.1; done
  [ -S "$d/munge/munge.socket" ] || { echo "slurm-local: munged did not start (see $d/log/munged.log)" >&2; exit 1; }

  local host cpus mem_mb ctld_port d_port user
  host=$(hostname -s)
  cpus=$(nproc)
  mem_mb=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
  ctld_port=$(free_port)
  d_port=$(free_port "$ctld_port")
  user=$(id -un)
  cat > "$d/slurm.conf" <<EOF
# Written by tools/slurm-local.sh: a one-node Slurm for crushlab's tests.
ClusterName=crushlab-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$d/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/run/slurmctld.pid
SlurmdPidFile=$d/run/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=task=1
JobAcctGatherParams=OverMemoryKill
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
MinJobAge=3600
KillWait=30
SlurmctldTimeout=30
SlurmdTimeout=60
InactiveLimit=0
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  printf 'export SLURM_CONF=%s\n' "$d/slurm.conf" > "$d/env"
  export SLURM_CONF="$d/slurm.conf"

  /usr/sbin/slurmctld -f "$d/slurm.conf" -i
  /usr/sbin/slurmd -f "$d/slurm.conf" -N "$host"
  # Ready when the node is idle (it registers within a few seconds).
  local state=""
  for _ in $(seq 120); do
    state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
    case "$state" in idle*|mix*|alloc*) break ;; esac
    sleep 0.5
  done
  case "$state" in
    idle*|mix*|alloc*) ;;
    *) echo "slurm-local: the node did not come up (state '${state:-none}'); logs in $d/log/" >&2
       tail -n 20 "$d/log/slurmctld.log" "$d/log/slurmd.log" >&2 || true
       stop "$d"; exit 1 ;;
  esac
  if [ -n "$owner" ]; then
    # The watcher: whatever ends the owner (a failed assertion, a timeout, SIGKILL), the daemons stop.
    (
      trap '' INT
      while kill -0 "$owner" 2>/dev/null && [ -s "$d/run/slurmctld.pid" ]; do sleep 2; done
      stop "$d"
    ) > /dev/null 2>&1 < /dev/null &
    echo $! > "$d/run/watcher.pid"
  fi
  echo "slurm-local: node $host ($cpus CPUs, $mem_mb MB) up; SLURM_CONF=$d/slurm.conf" >&2
}

case "$action" in
  start) start ;;
  stop) [ -d "$dir" ] && stop "$(cd "$dir" && pwd)"; exit 0 ;;
  *) usage ;;
esac
