#!/bin/sh
# Issue 13.4b: a real single-node Slurm cluster (munged, slurmctld, slurmd on loopback, no systemd), started here
# and stopped afterwards, runs a 40-job manifest as a 4-task array job (`glint batch --shard auto`); the union of
# the tasks' images is the one-process batch's, byte for byte (docs/batch.md, "Sharding", which describes the set-up).
# Skips (77), saying why, where Slurm or munge is not installed or the daemons do not start.
# Usage: batch_slurm_test.sh GLINT WORK
set -u
glint=$1
work=$2
for tool in munged slurmctld slurmd sbatch scancel sinfo; do
  if ! command -v $tool > /dev/null 2>&1; then
    echo "skipped: $tool is not installed (apt-get install slurm-wlm munge)"
    exit 77
  fi
done
rm -rf "$work"
base="$work/cluster"
mkdir -p "$base/state" "$base/spool" "$work/whole" "$work/array"
chmod 755 "$base"
manifest="$work/jobs.jsonl"
sh "$(dirname "$0")/batch_jobs_40.sh" > "$manifest"

stop_cluster() {
  SLURM_CONF="$base/slurm.conf" scancel --full --quiet -u "$(id -un)" 2> /dev/null
  for daemon in slurmd slurmctld munged; do
    [ -f "$base/$daemon.pid" ] && kill "$(cat "$base/$daemon.pid")" 2> /dev/null
  done
  sleep 0.5
  # Jobs outlive slurmd: sweep what still carries this cluster's configuration.
  for environ in /proc/[0-9]*/environ; do
    if grep -qs "SLURM_CONF=$base/slurm.conf" "$environ"; then
      pid=${environ#/proc/}
      kill -9 "${pid%/environ}" 2> /dev/null
    fi
  done
  for daemon in slurmd slurmctld munged; do
    [ -f "$base/$daemon.pid" ] && kill -9 "$(cat "$base/$daemon.pid")" 2> /dev/null
  done
}
trap stop_cluster EXIT

skip() {
  echo "skipped: $1"
  for log in munged slurmctld slurmd; do
    [ -f "$base/$log.log" ] && { echo "--- $log.log"; tail -5 "$base/$log.log"; }
  done
  exit 77
}

# munge: a key of our own, everything under $base.
dd if=/dev/urandom of="$base/munge.key" bs=1024 count=1 2> /dev/null
chmod 400 "$base/munge.key"
munged --force --key-file="$base/munge.key" --socket="$base/munge.socket" --pid-file="$base/munged.pid" \
  --log-file="$base/munged.log" --seed-file="$base/munge.seed" || skip "munged did not start"

# Private ports, moved on where they are taken.
port=16817
if command -v ss > /dev/null 2>&1; then
  while ss -ltnH | grep -Eq ":($port|$((port + 1))) "; do port=$((port + 2)); done
fi
user=$(id -un)
node=$(slurmd -C | head -1 | sed -e 's/^NodeName=[^ ]*/NodeName=node0 NodeHostname=localhost NodeAddr=127.0.0.1/')
cat > "$base/slurm.conf" << CONF
ClusterName=glinttest
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$base/munge.socket
CredType=cred/munge
StateSaveLocation=$base/state
SlurmdSpoolDir=$base/spool
SlurmctldPidFile=$base/slurmctld.pid
SlurmdPidFile=$base/slurmd.pid
SlurmctldLogFile=$base/slurmctld.log
SlurmdLogFile=$base/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
MinJobAge=4
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
$node
PartitionName=main Nodes=node0 Default=YES MaxTime=INFINITE State=UP
CONF
echo "CgroupPlugin=cgroup/v1" > "$base/cgroup.conf"
export SLURM_CONF="$base/slurm.conf"
slurmctld -f "$SLURM_CONF" || skip "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N node0 || skip "slurmd did not start"
tries=0
until sinfo -h -o %T 2> /dev/null | grep -q idle; do
  tries=$((tries + 1))
  [ $tries -gt 40 ] && skip "the node did not come up within 20 s"
  sleep 0.5
done

(cd "$work/whole" && "$glint" batch "$manifest" > whole.jsonl 2> whole.log) || { echo "FAIL: the one-process batch"; exit 1; }
# The job script docs/batch.md shows, with the manifest and glint passed as arguments (--export would fetch a login
# environment for every task).
cat > "$work/render.sh" << 'SCRIPT'
#!/bin/sh
cd "$3" && exec "$1" batch "$2" --shard auto
SCRIPT
chmod +x "$work/render.sh"
timeout 120 sbatch --wait --quiet --array=0-3 --output="$work/array/task-%a.jsonl" --error="$work/array/task-%a.log" \
  "$work/render.sh" "$glint" "$manifest" "$work/array"
submitted=$?

status=0
for task in 0 1 2 3; do
  ok=$(grep -c '"status":"ok"' "$work/array/task-$task.jsonl" 2> /dev/null || echo 0)
  if [ "$ok" -ne 10 ]; then
    echo "FAIL: array task $task rendered $ok jobs, not 10 (sbatch exit $submitted)"
    cat "$work/array/task-$task.log" 2> /dev/null
    status=1
  fi
done
count=0
for image in "$work/whole"/*.png; do
  count=$((count + 1))
  if ! cmp -s "$image" "$work/array/$(basename "$image")"; then
    echo "FAIL: $(basename "$image") differs between the one-process batch and the Slurm array (or is missing)"
    status=1
  fi
done
[ "$count" -eq 40 ] || { echo "FAIL: the one-process batch wrote $count images, not 40"; status=1; }
[ $status -eq 0 ] && echo "the Slurm array's 4 tasks rendered the 40 jobs, byte for byte the one-process batch's"
exit $status
