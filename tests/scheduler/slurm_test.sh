#!/usr/bin/env bash
# A private single-node Slurm cluster in a temporary folder (its own slurm.conf, ports and munge
# key; nothing of the machine's own configuration is read or touched), three job arrays on it:
# examples/schedulers/slurm_render.sbatch as submitted (a render with --shard auto), an NPY bake
# whose array does not start at 0, and a batch whose task list is split across the array;
# merged, each equals one process's outputs byte for byte.
# Every daemon the test starts is stopped by its pid on the way out.
#   tests/scheduler/slurm_test.sh SKINBAKE_BINARY SOURCE_DIR
BIN=$1 SRC=$2
source "$(dirname "$0")/common.sh"
for tool in slurmctld slurmd sbatch squeue sinfo munged; do
  command -v "$tool" >/dev/null ||
    skip "$tool is not installed (scripts/setup.sh --test installs slurm-wlm and munge)"
done
# slurmd starts each job as its submitter, which needs root; CI runs the suite as root.
[ "$(id -u)" -eq 0 ] || skip "a private Slurm cluster needs root (slurmd switches to the job's user)"

D=$(mktemp -d)
chmod 700 "$D"  # munged refuses a socket folder others can write to
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  rm -rf "$D"
}
trap cleanup EXIT
logs() {
  for f in "$D"/*.log; do echo "--- $f"; tail -n 20 "$f"; done >&2
}

# munge: a key of its own, and socket, pid, seed and log files in the temporary folder.
dd if=/dev/urandom of="$D/munge.key" bs=1024 count=1 status=none
chmod 400 "$D/munge.key"
munged --key-file="$D/munge.key" --socket="$D/munge.sock" --pid-file="$D/munged.pid" \
  --log-file="$D/munged.log" --seed-file="$D/munge.seed" --force
for _ in $(seq 50); do [ -s "$D/munged.pid" ] && break; sleep 0.1; done
[ -s "$D/munged.pid" ] || { logs; fail "munged did not start"; }
pids+=("$(cat "$D/munged.pid")")

# Two free TCP ports for slurmctld and slurmd.
read -r CTLD_PORT SLURMD_PORT < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
HOST=$(hostname -s)
mkdir -p "$D/state" "$D/spool" "$D/status"
cat >"$D/slurm.conf" <<CONF
ClusterName=skinbake-test
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$D/munge.sock
CredType=cred/munge
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/slurmctld.log
SlurmdLogFile=$D/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$D/slurm.conf
slurmctld -D -f "$SLURM_CONF" >"$D/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$HOST" >"$D/slurmd.out.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 0.2
done
sinfo -h -o %T 2>/dev/null | grep -q idle || { logs; fail "the Slurm node did not come up"; }
echo "ok: slurmctld and slurmd up on ports $CTLD_PORT, $SLURMD_PORT"

# The work, into folder $1 ("sharded" or "single"), with more options after it. The render is
# the example script's command line.
mkdir -p "$D/sharded" "$D/single" "$D/bin"
ln -s "$BIN" "$D/bin/skinbake"  # the example script runs `skinbake` from PATH
export PATH=$D/bin:$PATH
render() { "$BIN" render "$TUBE" "$1/frames" --size 1024x1024 --resume --quiet "${@:2}"; }
bake() { "$BIN" bake "$TUBE" "$1/cache/tube.npy" --normals --fps 24 --quiet "${@:2}"; }
for where in sharded single; do
  cat >"$D/$where/jobs.json" <<JOBS
{"schema": "skinbake-batch/1", "jobs": [
  {"asset": "$TUBE", "clips": ["0"], "outputs": [
    {"command": "bake", "output": "batch/{asset}.mdd", "options": {"frames": "0-20"}},
    {"command": "render", "output": "batch/{asset}-frames", "options": {"size": "32x32", "frames": "0-4"}},
    {"command": "weights", "output": "batch/{asset}-weights", "options": {"joint": "spine_2", "size": "32x32"}}]}]}
JOBS
done

# Each array task records its exit status; squeue tells when all have left the queue.
submit() {  # NAME ARRAY COMMAND...
  local name=$1 array=$2
  shift 2
  sbatch --parsable --array="$array" -J "$name" -o "$D/$name-%a.log" \
    --wrap "$* ; echo \$? > $D/status/$name-\$SLURM_ARRAY_TASK_ID"
}
sbatch --parsable --array=0-3 -o "$D/render-%a.log" "$SRC/examples/schedulers/slurm_render.sbatch" \
  "$TUBE" "$D/sharded/frames"
submit bake 10-12 "$BIN" bake "$TUBE" "$D/sharded/cache/tube.npy" --normals --fps 24 --quiet --shard auto
submit batch 0-1 "$BIN" batch "$D/sharded/jobs.json" --shard auto --jobs 1 --quiet
for _ in $(seq 600); do
  [ -z "$(squeue -h -o %i)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -o %i)" ] || { logs; fail "the jobs did not finish in 5 minutes"; }
statuses=$(ls "$D/status" | wc -l)
[ "$statuses" -eq 5 ] || { logs; fail "$statuses of 5 array tasks reported back"; }
for f in "$D"/status/*; do
  [ "$(cat "$f")" = 0 ] || { cat "$D/$(basename "$f").log" "$D"/*-*.log >&2; fail "task $(basename "$f") exited $(cat "$f")"; }
done
# The render array's tasks show in the merge: a failed one is a missing shard.
"$BIN" merge "$D/sharded/frames" "$D/sharded/frames" || { cat "$D"/render-*.log >&2; fail "merge"; }
echo "ok: 9 array tasks ran under Slurm"
"$BIN" merge "$D/sharded/cache/tube.npy" "$D/sharded/cache"
render "$D/single"
bake "$D/single"
"$BIN" batch "$D/single/jobs.json" --quiet
same_outputs "$D/sharded/frames" "$D/single/frames"
same_outputs "$D/sharded/cache" "$D/single/cache"
same_outputs "$D/sharded/batch" "$D/single/batch"
