#!/usr/bin/env bash
# A real single-node Slurm cluster for the tests, from Debian's packages and without
# systemd: munged, slurmctld and slurmd run in the background, each in its own session, with
# every key, socket, state, spool, log, pid file and the configuration under one folder.
#   slurm_cluster.sh start DIR   starts it and writes DIR/env (SLURM_CONF and the partition);
#                                exits 77 (skip) with a message when Slurm cannot start here
#   slurm_cluster.sh stop DIR    cancels every job, then stops the daemons and leftover steps
set -uo pipefail
command=${1:?usage: slurm_cluster.sh start|stop DIR}
dir=${2:?usage: slurm_cluster.sh start|stop DIR}

skip() { echo "slurm cluster: cannot start here: $*" >&2; stop_cluster; exit 77; }

stop_cluster() {
  if [ -f "$dir/slurm.conf" ]; then
    SLURM_CONF=$dir/slurm.conf scancel --full --quiet --user="$(id -un)" 2> /dev/null
    sleep 1
  fi
  for pidfile in "$dir"/run/slurmd.pid "$dir"/run/slurmctld.pid "$dir"/run/munged.pid; do
    [ -f "$pidfile" ] && kill "$(cat "$pidfile")" 2> /dev/null
  done
  # slurmstepd can outlive slurmd: stop the steps this cluster's spool started
  pkill -f "slurmstepd.*$dir" 2> /dev/null
  sleep 0.5
  for pidfile in "$dir"/run/*.pid; do
    [ -f "$pidfile" ] && kill -9 "$(cat "$pidfile")" 2> /dev/null
  done
  return 0
}

free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

start_cluster() {
  for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel sinfo python3; do
    command -v "$tool" > /dev/null || skip "$tool is not installed (scripts/setup.sh installs munge and Slurm)"
  done
  mkdir -p "$dir"/munge "$dir"/state "$dir"/spool "$dir"/log "$dir"/run
  chmod 755 "$dir" "$dir"/munge  # munged refuses a socket folder without world-execute
  mungekey --create --keyfile="$dir/munge/munge.key" > "$dir/log/mungekey.log" 2>&1 || skip "mungekey failed"
  setsid munged --foreground --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/socket" \
    --pid-file="$dir/run/munged.pid" --seed-file="$dir/munge/seed" --log-file="$dir/log/munged.log" \
    > /dev/null 2>&1 < /dev/null &
  for _ in $(seq 50); do [ -S "$dir/munge/socket" ] && break; sleep 0.1; done
  [ -S "$dir/munge/socket" ] || skip "munged did not start ($(tail -1 "$dir/log/munged.log" 2> /dev/null))"

  local cpus ctld_port slurmd_port
  cpus=$(nproc)
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  cat > "$dir/slurm.conf" <<CONF
ClusterName=srltest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/socket,cred_expire=10
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/log/jobcomp.txt
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=batch_sched_delay=0,sched_interval=5
ReturnToService=2
KillWait=5
MinJobAge=300
MailProg=/bin/true
MpiDefault=none
NodeName=srlnode NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=srlnode Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  setsid slurmctld -D -f "$SLURM_CONF" > "$dir/log/slurmctld.out" 2>&1 < /dev/null &
  setsid slurmd -D -N srlnode -f "$SLURM_CONF" > "$dir/log/slurmd.out" 2>&1 < /dev/null &
  for _ in $(seq 150); do
    sinfo -h -o "%T" 2> /dev/null | grep -qx idle && break
    sleep 0.2
  done
  sinfo -h -o "%T" 2> /dev/null | grep -qx idle ||
    skip "the node did not become idle ($(tail -2 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" 2> /dev/null | tr '\n' ' '))"
  printf 'export SLURM_CONF=%q\nSLURM_PARTITION=test\n' "$SLURM_CONF" > "$dir/env"
  echo "slurm cluster: up in $dir (ports $ctld_port, $slurmd_port; $cpus CPUs)" >&2
}

case "$command" in
  start) start_cluster ;;
  stop) stop_cluster ;;
  *) echo "usage: slurm_cluster.sh start|stop DIR" >&2; exit 2 ;;
esac
