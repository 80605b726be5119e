#!/bin/bash
# Test jobs/slurm.sbatch for real on this machine: start a single-node Slurm cluster from Debian's
# packages (installed with apt if missing: slurmctld slurmd slurm-client munge), submit the batch
# script with `sbatch --wait`, check the result file, and stop the cluster again.
#
#   scripts/slurm_local.sh [TRIBOMC] [SCENE] [WORKDIR]
#
# Everything the cluster writes (config, state, spool, logs) lives in WORKDIR (default: a fresh
# temporary folder), the munge key and socket in a folder of their own under /tmp (removed at the
# end); no system service is touched. Pitfalls handled
# here (TOOLCHAIN.md): the munge socket directory must be 0755 and the key 0600, owned by munge's
# user; clients find the config through SLURM_CONF and munge through AuthInfo=socket=...;
# NodeAddr=127.0.0.1 and `slurmd -N $(hostname -s)` avoid name resolution; proctrack/linuxproc
# with task/none needs no cgroups.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tribomc=${1:-${TRIBOMC:-$root/build/tribomc}}
scene=${2:-$root/tests/ensemble/scenes/repro.toml}
work=${3:-$(mktemp -d /tmp/tribomc-slurm.XXXXXX)}
tribomc=$(readlink -f "$tribomc"); scene=$(readlink -f "$scene")
mkdir -p "$work"; work=$(readlink -f "$work")

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v sbatch >/dev/null ||
   ! command -v munged >/dev/null; then
  echo "installing slurmctld slurmd slurm-client munge with apt"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurmctld slurmd slurm-client munge >/dev/null
fi

host=$(hostname -s)
cpus=$(nproc)
user=$(id -un)
munge_user=$(stat -c %U /etc/munge 2>/dev/null || echo root)
# munged runs as munge's user and must reach its files through every parent folder: WORKDIR may
# sit below a private folder (a mktemp -d clone is 0700), so the munge files get a folder of their
# own directly under /tmp.
mdir=$(mktemp -d /tmp/tribomc-munge.XXXXXX)
mkdir -p "$work"/{state,spool,log,tmp,job} "$mdir"/{run,lib,log}
chmod 0755 "$work" "$mdir" "$mdir/run"
key="$mdir/munge.key"
dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
chmod 0600 "$key"
chown -R "$munge_user" "$mdir"
sock="$mdir/run/munge.socket"

cat > "$work/slurm.conf" <<CONF
ClusterName=tribomc-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
SlurmUser=$user
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
TmpFS=$work/tmp
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
CONF
export SLURM_CONF="$work/slurm.conf"

munged_pid=""
cleanup() {
  set +e
  [ -f "$work/slurmd.pid" ] && kill "$(cat "$work/slurmd.pid")" 2>/dev/null
  [ -f "$work/slurmctld.pid" ] && kill "$(cat "$work/slurmctld.pid")" 2>/dev/null
  sleep 1
  [ -n "$munged_pid" ] && kill "$munged_pid" 2>/dev/null
  [ -f "$mdir/munged.pid" ] && kill "$(cat "$mdir/munged.pid")" 2>/dev/null
  sleep 0.2
  rm -rf "$mdir"
}
trap cleanup EXIT

t0=$(date +%s)
runuser_cmd=()
[ "$munge_user" != root ] && [ "$(id -u)" = 0 ] && runuser_cmd=(runuser -u "$munge_user" --)
"${runuser_cmd[@]}" munged --key-file="$key" --socket="$sock" --pid-file="$mdir/munged.pid" \
  --log-file="$mdir/log/munged.log" --seed-file="$mdir/lib/munged.seed" --force
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N "$host"
for _ in $(seq 1 60); do
  if sinfo -h -o %T 2>/dev/null | grep -qE "idle|mixed|alloc"; then break; fi
  sleep 0.5
done
sinfo

cd "$work/job"
out="$work/job/slurm_test.h5"
rm -f "$out"
echo "submitting: sbatch --wait --ntasks=2 jobs/slurm.sbatch $scene $out"
TRIBOMC="$tribomc" sbatch --wait --ntasks=2 --export=ALL,TRIBOMC="$tribomc" --chdir="$work/job" \
  "$root/jobs/slurm.sbatch" "$scene" "$out" --quiet
echo "job output:"; cat "$work"/job/tribomc-*.out

/usr/bin/python3 - "$out" <<'PY'
import h5py, sys
with h5py.File(sys.argv[1], "r") as f:
    st = f["samples/status"][()]
    ok = int(f.attrs["complete"]) == 1 and int(f.attrs["n_ranks"]) == 2 and (st >= 0).all()
    print(f"result: complete = {int(f.attrs['complete'])}, n_ranks = {int(f.attrs['n_ranks'])}, "
          f"{int((st == 0).sum())} ok, {int((st == 1).sum())} failed, {int((st < 0).sum())} not run")
    sys.exit(0 if ok else 1)
PY
echo "slurm round trip: $(( $(date +%s) - t0 )) s"
