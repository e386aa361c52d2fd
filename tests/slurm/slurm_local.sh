#!/usr/bin/env bash
# A one-node SLURM on this machine, everything under one directory (Debian's munged, slurmctld and
# slurmd, run as root): to try scripts/cluster.py without a cluster, and for tests/slurm/test_slurm.sh.
#   bash tests/slurm/slurm_local.sh start DIR    prints `export SLURM_CONF=DIR/slurm.conf`; the daemons in DIR/pids (pid, start time, name)
#   bash tests/slurm/slurm_local.sh stop DIR     stops them by those pids, each only if it is still that process
# proctrack/linuxproc and task/none (no cgroups), select/cons_tres over the machine's cores.
set -euo pipefail
cmd=${1:?start or stop}; dir=${2:?directory}
# a process as DIR/pids names it: "pid start-time name" (start time: field 22 of /proc/pid/stat, ticks
# since boot), so that a pid reused by another process after ours ended is never signalled
identity() { local st; st=$(cat "/proc/$1/stat" 2>/dev/null) || return 1; st=${st##*) }; set -- "$1" $st; echo "$1 ${21} $(cat "/proc/$1/comm" 2>/dev/null)"; }
remember() { identity "$1" >> "$dir/pids" || { echo "the $2 just started (pid $1) is gone; logs in $dir/log" >&2; exit 1; }; }
still_ours() { local now; now=$(identity "$1") && [ "$now" = "$1 $2 $3" ]; }
case "$cmd" in
start)
  for exe in munged slurmctld slurmd sinfo; do
    command -v "$exe" >/dev/null || { echo "missing $exe (scripts/setup_yade.sh installs slurmctld, slurmd, slurm-client, munge)" >&2; exit 1; }
  done
  mkdir -p "$dir"/{munge,state,spool,log}
  dir=$(cd "$dir" && pwd)
  : > "$dir/pids"
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 711 "$dir/munge"; chmod 400 "$dir/munge/munge.key"
  munged --foreground --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.sock" \
         --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munge.seed" >"$dir/log/munged.out" 2>"$dir/log/munged.err" &
  remember $! munged
  for _ in $(seq 50); do [ -S "$dir/munge/munge.sock" ] && break; sleep 0.1; done
  [ -S "$dir/munge/munge.sock" ] || { cat "$dir/log/munged.log" >&2; exit 1; }
  host=$(hostname -s)
  # two ports from this shell's pid, away from SLURM's defaults (a system SLURM may use those)
  port=$((20000 + ($$ % 20000)))
  cat > "$dir/slurm.conf" <<EOF
ClusterName=yrlocal
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
# cred_expire: also how long a requeued job waits before it may start again (default 120 s)
AuthInfo=socket=$dir/munge/munge.sock,cred_expire=10
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SchedulerType=sched/backfill
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobRequeue=1
ReturnToService=2
MinJobAge=3600
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=2
NodeName=$host CPUs=$(nproc --all) State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -D -i -f "$SLURM_CONF" >"$dir/log/slurmctld.out" 2>&1 &
  remember $! slurmctld
  slurmd -D -f "$SLURM_CONF" >"$dir/log/slurmd.out" 2>&1 &
  remember $! slurmd
  for _ in $(seq 150); do
    if sinfo -h -o '%t' 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
      echo "export SLURM_CONF=$SLURM_CONF"
      exit 0
    fi
    sleep 0.2
  done
  tail -n 20 "$dir"/log/* >&2
  echo "the local SLURM did not come up (logs above)" >&2
  exit 1 ;;
stop)
  [ -d "$dir" ] || exit 0
  dir=$(cd "$dir" && pwd)   # absolute: the job processes' SLURM_CONF is
  [ -f "$dir/pids" ] || exit 0
  # the jobs first, so that no slurmstepd outlives its slurmd
  if [ -f "$dir/slurm.conf" ]; then
    export SLURM_CONF="$dir/slurm.conf"
    scancel --full --quiet --user=root 2>/dev/null || true
    for _ in $(seq 50); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.1; done
  fi
  # and any job process left behind: one that this cluster's slurmd started (SLURM_JOB_ID in its
  # environment, and this cluster's SLURM_CONF, which no other process has), by its pid
  for env in /proc/[0-9]*/environ; do
    vars=$( { tr '\0' '\n' < "$env"; } 2>/dev/null || true)
    if grep -qxF "SLURM_CONF=$dir/slurm.conf" <<<"$vars" && grep -q "^SLURM_JOB_ID=" <<<"$vars"; then
      p=${env#/proc/}; p=${p%/environ}
      [ "$p" != $$ ] && kill -9 "$p" 2>/dev/null || true
    fi
  done
  # the daemons, each only while its pid is still the process started (same start time and name)
  mapfile -t daemons < "$dir/pids"
  for d in "${daemons[@]}"; do
    set -- $d
    if [ $# = 3 ] && still_ours "$1" "$2" "$3"; then kill "$1" 2>/dev/null || true
    else echo "slurm_local.sh stop: pid ${1:-?} is no longer the ${3:-process} started here: not signalled" >&2; fi
  done
  for _ in $(seq 30); do
    alive=0; for d in "${daemons[@]}"; do set -- $d; [ $# = 3 ] && still_ours "$1" "$2" "$3" && alive=1; done
    [ $alive = 0 ] && break; sleep 0.1
  done
  for d in "${daemons[@]}"; do set -- $d; [ $# = 3 ] && still_ours "$1" "$2" "$3" && kill -9 "$1" 2>/dev/null; done
  rm -f "$dir/pids" ;;
*) echo "usage: slurm_local.sh start|stop DIR" >&2; exit 2 ;;
esac
