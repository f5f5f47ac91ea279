#!/bin/sh
# Runs a command beside a private single-node Slurm cluster: munged, slurmctld and slurmd from Debian's packages
# (munge, slurmctld, slurmd, slurm-client), started in a temp dir with a throwaway munge key and slurm.conf, and
# every daemon stopped by its pid when the command ends, however it ends (trap). The command finds the cluster
# through SLURM_CONF (and MLW_SLURM_DIR, the temp dir). Where the daemons cannot start (not root, packages
# missing, a daemon that does not come up) the command runs with MLW_SLURM_UNAVAILABLE saying why, and skips.
# Usage: with_slurm.sh COMMAND [ARGUMENT...]
set -u
PATH="$PATH:/usr/sbin:/sbin"
export PATH


run_without_cluster () {
  reason="$1"
  shift
  MLW_SLURM_UNAVAILABLE="$reason"
  export MLW_SLURM_UNAVAILABLE
  echo "with_slurm.sh: no cluster: $reason" >&2
  "$@"
  exit $?
}

if [ "$(id -u)" -ne 0 ]; then
  run_without_cluster "not root (slurmd and munged need root here)" "$@"
fi
for tool in munged slurmctld slurmd sbatch squeue scancel sinfo runuser; do
  command -v "$tool" > /dev/null 2>&1 ||
    run_without_cluster "$tool not found (apt-get install munge slurmctld slurmd slurm-client)" "$@"
done
if ! id munge > /dev/null 2>&1; then
  run_without_cluster "no munge user (the munge package creates it)" "$@"
fi

dir=$(mktemp -d "${TMPDIR:-/tmp}/mlw_slurm.XXXXXX") || exit 1
chmod 755 "$dir"
mkdir -p "$dir/munge" "$dir/munge-run" "$dir/state" "$dir/spool" "$dir/log"
pids=""
stop () {
  # Jobs still in this private cluster first (a failed test may leave some), then each daemon by the pid it
  # wrote, never by name.
  if [ -s "$dir/slurmctld.pid" ] && [ -n "$(squeue -h -o %A 2>/dev/null)" ]; then
    scancel --quiet --user="$(id -un)" 2>/dev/null
    tries=0
    while [ -n "$(squeue -h -o %A 2>/dev/null)" ] && [ "$tries" -lt 50 ]; do
      tries=$((tries + 1))
      sleep 0.2
    done
  fi
  for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge-run/munged.pid"; do
    if [ -s "$pidfile" ]; then
      pid=$(cat "$pidfile")
      kill "$pid" 2>/dev/null
      tries=0
      while kill -0 "$pid" 2>/dev/null && [ "$tries" -lt 50 ]; do
        tries=$((tries + 1))
        sleep 0.1
      done
      kill -9 "$pid" 2>/dev/null
    fi
  done
  rm -rf "$dir"
}
trap 'stop' EXIT
trap 'exit 130' INT TERM HUP

fail_start () {
  reason="$1"
  shift
  echo "with_slurm.sh: $reason; logs:" >&2
  for log in "$dir"/log/* "$dir"/munge/munged.log; do
    [ -f "$log" ] && { echo "--- $log" >&2; tail -n 20 "$log" >&2; }
  done
  MLW_SLURM_UNAVAILABLE="$reason (see the logs above)"
  export MLW_SLURM_UNAVAILABLE
  "$@"
}

# munge: a throwaway key, the daemon as the munge user on a private socket.
head -c 1024 /dev/urandom > "$dir/munge/munge.key"
chown -R munge:munge "$dir/munge" "$dir/munge-run"
chmod 700 "$dir/munge"
chmod 755 "$dir/munge-run"  # munged wants its socket folder open to all
chmod 400 "$dir/munge/munge.key"
socket="$dir/munge-run/munge.socket"
runuser -u munge -- munged --key-file="$dir/munge/munge.key" --socket="$socket" \
  --pid-file="$dir/munge-run/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" \
  > "$dir/log/munged.out" 2>&1
host=$(hostname -s)
# Everything on the loopback address (no reliance on the host name resolving); ports of this cluster alone (another test run may have one up): from the shell's pid.
port=$((20000 + ($$ % 10000) * 2))
# At least 4 CPUs declared (config_overrides: slurmd takes the configured count), so that a test's array of 4
# one-CPU tasks runs at once also on a 2-core machine.
cpus=$(nproc)
[ "$cpus" -lt 4 ] && cpus=4
memory=$(awk '/MemTotal/ { print int($2 / 1024) - 512 }' /proc/meminfo)
cat > "$dir/slurm.conf" <<CONF
ClusterName=mlwtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmdParameters=config_overrides
SchedulerType=sched/backfill
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SlurmctldTimeout=30
SlurmdTimeout=30
KillWait=2
InactiveLimit=0
MinJobAge=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
SLURM_CONF="$dir/slurm.conf"
MLW_SLURM_DIR="$dir"
export SLURM_CONF MLW_SLURM_DIR

tries=0
until [ -S "$socket" ]; do
  tries=$((tries + 1))
  if [ "$tries" -ge 50 ]; then
    fail_start "munged did not start" "$@"
    exit $?
  fi
  sleep 0.1
done
slurmctld -f "$SLURM_CONF" > "$dir/log/slurmctld.out" 2>&1
slurmd -f "$SLURM_CONF" > "$dir/log/slurmd.out" 2>&1
# The node reports idle once both daemons talk (about 3 s).
tries=0
until sinfo -h -N -o '%T' 2>/dev/null | grep -q '^idle'; do
  tries=$((tries + 1))
  if [ "$tries" -ge 150 ]; then
    fail_start "the Slurm node did not come up idle within 30 s" "$@"
    exit $?
  fi
  sleep 0.2
done
"$@"
