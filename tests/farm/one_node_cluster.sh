# shellcheck shell=bash
# A private one-node Slurm cluster for tests and benchmarks, sourced by bash scripts
# (tests/farm/slurm_cluster_test.sh, bench/farm_tasks.sh; docs/farm.md). cluster_start brings
# up munged (its own socket), slurmctld and slurmd in a temporary folder: free ports on
# 127.0.0.1, SlurmUser root, proctrack/linuxproc, task/none, select/cons_tres with CR_CPU, the
# CPU count `slurmd -C` reports, no accounting. cluster_stop cancels the cluster's jobs and
# stops only the three daemons cluster_start started, by the pids in their pid files. Both
# need root (SlurmdUser root; munged runs as the munge user). The caller defines
# `fail MESSAGE` (print and exit non-zero) and calls cluster_stop from its EXIT trap.
# Sets: CLUSTER_DIR, SLURM_CONF (exported), CLUSTER_CPUS.

# Slurm, munge and ffmpeg (the gather's MP4) come from build.sh's package list; installed the
# same way when missing.
cluster_install() {
  local src=$1
  if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
    ! command -v munged >/dev/null || ! command -v ffmpeg >/dev/null; then
    "$src/build.sh" setup
  fi
  local tool
  for tool in slurmctld slurmd munged sbatch squeue scontrol scancel sinfo runuser ffmpeg ffprobe; do
    command -v "$tool" >/dev/null || fail "$tool is not installed (slurm-wlm, munge, ffmpeg)"
  done
  [ -f /etc/munge/munge.key ] || fail "/etc/munge/munge.key is missing (installing munge makes it)"
}

# A free TCP port on 127.0.0.1 away from Slurm's defaults (6817, 6818), not $1.
cluster_free_port() {
  local p
  for _ in $(seq 100); do
    p=$((20000 + RANDOM % 30000))
    [ "$p" = "${1:-}" ] && continue
    if command -v ss >/dev/null; then
      [ -z "$(ss -Htan "sport = :$p")" ] && { echo "$p"; return 0; }
    elif ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
      echo "$p"
      return 0
    fi
  done
  return 1
}

cluster_logs() {
  local f
  for f in "$CLUSTER_DIR"/log/*.log "$CLUSTER_DIR"/log/*.out "$CLUSTER_DIR"/munge/munged.log; do
    [ -s "$f" ] && { echo "---- $f (last 40 lines)"; tail -n 40 "$f"; }
  done
  return 0
}

cluster_start() {
  [ "$(id -u)" -eq 0 ] || fail "needs root: slurmd runs the jobs as SlurmdUser root"
  CLUSTER_DIR=$(mktemp -d "${TMPDIR:-/tmp}/blanch-slurm.XXXXXX")
  local d=$CLUSTER_DIR
  chmod 755 "$d" # munged wants every folder above its socket searchable by all
  mkdir -p "$d/state" "$d/spool" "$d/run" "$d/log" "$d/munge"
  chown munge:munge "$d/munge"
  chmod 755 "$d/munge"
  export SLURM_CONF=$d/slurm.conf
  local ctld_port slurmd_port
  ctld_port=$(cluster_free_port) || fail "no free port"
  slurmd_port=$(cluster_free_port "$ctld_port") || fail "no free port"
  CLUSTER_CPUS=$(slurmd -C | sed -n 's/.* CPUs=\([0-9]*\).*/\1/p')
  [ -n "$CLUSTER_CPUS" ] || fail "slurmd -C reports no CPUs: $(slurmd -C 2>&1)"
  cat >"$SLURM_CONF" <<EOF
ClusterName=blanchtest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge/munge.socket
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/run/slurmctld.pid
SlurmdPidFile=$d/run/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MailProg=/bin/true
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=localhost NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=$CLUSTER_CPUS RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  # The daemons detach; their stdio goes to files so that none holds the caller's pipes open.
  runuser -u munge -- /usr/sbin/munged --socket="$d/munge/munge.socket" \
    --pid-file="$d/munge/munged.pid" --log-file="$d/munge/munged.log" \
    --seed-file="$d/munge/munged.seed" </dev/null >"$d/log/munged.out" 2>&1 ||
    fail "munged did not start: $(cat "$d/log/munged.out")"
  slurmctld </dev/null >"$d/log/slurmctld.out" 2>&1 || fail "slurmctld did not start"
  slurmd -N localhost </dev/null >"$d/log/slurmd.out" 2>&1 || fail "slurmd did not start"
  for _ in $(seq 150); do
    [ "$(sinfo -h -n localhost -o %t 2>/dev/null)" = idle ] && break
    sleep 0.2
  done
  [ "$(sinfo -h -n localhost -o %t 2>/dev/null)" = idle ] ||
    fail "the node is not idle after 30 s: $(sinfo -N 2>&1)"
  echo "cluster up: $CLUSTER_CPUS CPUs, slurmctld :$ctld_port, slurmd :$slurmd_port, in $d"
}

# Cancels the cluster's jobs, stops its daemons by pid (SIGTERM, SIGKILL after 5 s) and
# removes its folder. Safe to call when cluster_start stopped half way, and twice.
cluster_stop() {
  local d=${CLUSTER_DIR:-}
  [ -n "$d" ] && [ -d "$d" ] || return 0
  if [ -S "$d/munge/munge.socket" ] && [ -s "$d/run/slurmctld.pid" ]; then
    local jobs
    jobs=$(timeout 10 squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ') || true
    if [ -n "$jobs" ]; then
      # shellcheck disable=SC2086
      timeout 10 scancel $jobs 2>/dev/null || true
      for _ in $(seq 50); do
        [ -z "$(timeout 5 squeue -h 2>/dev/null)" ] && break
        sleep 0.2
      done
    fi
  fi
  local pids=() f p
  for f in "$d/run/slurmd.pid" "$d/run/slurmctld.pid" "$d/munge/munged.pid"; do
    [ -s "$f" ] && pids+=("$(cat "$f")")
  done
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do
      kill -0 "$p" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$p" 2>/dev/null || true
  done
  rm -rf "$d"
  CLUSTER_DIR=
}

# Waits (at most $2 seconds) until none of the jobs $1 ("12 13") is queued or running. Fails
# when one can never start because a job it depends on failed, unless one of them may still
# run (a requeued task).
wait_jobs() {
  local ids=${1// /,} deadline=$((SECONDS + $2)) q
  while :; do
    q=$(squeue -h -j "$ids" -o "%i %T %r" 2>/dev/null || true)
    [ -z "$q" ] && return 0
    if grep -q DependencyNeverSatisfied <<<"$q" && ! grep -qv DependencyNeverSatisfied <<<"$q"; then
      fail "a job failed, so its dependants never run: $q"
    fi
    [ "$SECONDS" -ge "$deadline" ] && fail "jobs $1 still queued after $2 s: $q"
    sleep 0.2
  done
}

# The job ids `blanch farm submit` printed ("job 12: ...").
job_ids() { awk '/^job [0-9]+:/ { sub(":", "", $2); printf "%s ", $2 }' "$1"; }
