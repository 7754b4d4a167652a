#!/usr/bin/env bash
# Runs README's Slurm recipe ("Run a campaign on Ray, Dask or Slurm") as written, on a
# one-node Slurm cluster started here, and checks that the merged file equals
# `squall campaign run` byte for byte.
#
# Needs root and Debian's slurm-wlm (Slurm 22.05; it brings munge):
#   apt-get install -y slurm-wlm
#   cargo build --release -p squall-cli
#   bash tools/slurm_recipe_check.sh [path/to/squall]
# It writes /etc/slurm/slurm.conf (a single node `$(hostname)` declared with 8 CPUs so the
# recipe's `--cpus-per-task=4` fits; `SlurmdParameters=config_overrides` lets slurmd accept
# more CPUs than the machine has), starts munged, slurmctld and slurmd if they are not
# running, and works in a scratch copy of the repository. Not part of `cargo xtask test`:
# it installs system daemons.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
squall="${1:-$repo/target/release/squall}"
[ -x "$squall" ] || { echo "no squall binary at $squall (cargo build --release -p squall-cli)" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "no sbatch: apt-get install -y slurm-wlm" >&2; exit 2; }
host="$(hostname)"

mkdir -p /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge /etc/slurm
chown munge:munge /run/munge 2>/dev/null || true
cat > /etc/slurm/slurm.conf <<EOF
ClusterName=squall-check
SlurmctldHost=$host
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
ReturnToService=2
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmdSpoolDir=/var/spool/slurmd
StateSaveLocation=/var/spool/slurmctld
SlurmUser=root
SlurmdUser=root
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
MpiDefault=none
NodeName=$host CPUs=8 RealMemory=4000 State=UNKNOWN
PartitionName=check Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES
EOF
pgrep -x munged >/dev/null || su -s /bin/sh munge -c /usr/sbin/munged
pgrep -x slurmctld >/dev/null || slurmctld
pgrep -x slurmd >/dev/null || slurmd
for _ in $(seq 30); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 1; done

work="$(mktemp -d)"
git -C "$repo" archive HEAD | tar -x -C "$work"
mkdir -p "$work/bin"
cp "$squall" "$work/bin/squall"
export PATH="$work/bin:$PATH"
cd "$work"
# README's two blocks, as written: the array script and the dependent merge line
python3 - <<'EOF'
s = open("README.md").read()
i = s.index("# shards.sh")
open("shards.sh", "w").write(s[s.rindex("```sh\n", 0, i) + 6 : s.index("```", i)])
j = s.index("sbatch --dependency", i)
open("merge.cmd", "w").write(s[j : s.index("\n", j)])
EOF
jobid=$(sbatch --parsable shards.sh)
merge=$(eval "$(sed 's/^sbatch /sbatch --parsable /' merge.cmd)")
echo "array job $jobid, merge job $merge"
for _ in $(seq 600); do squeue -h -j "$jobid,$merge" 2>/dev/null | grep -q . || break; sleep 1; done
squall campaign run scenarios/study-downburst.toml --out direct.json >/dev/null
if cmp study.json direct.json; then
  echo "ok: the Slurm shards merged ($(ls shards | wc -l) files) equal squall campaign run byte for byte ($work)"
else
  echo "FAIL: study.json differs from squall campaign run ($work)" >&2
  exit 1
fi
