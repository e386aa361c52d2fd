#!/usr/bin/env bash
# End to end on a local one-node SLURM (tests/slurm/slurm_local.sh): a reduced triaxial table (300 spheres
# to 10 % strain, C at mu_r 0 and 0.2, A at 0.2) submitted with scripts/cluster.py, gathered, then the
# same table under yade-batch, and the two gathered records compared field by field (wall and CPU
# times, dates, sessions and provenance left out) -> records/slurm_triaxial_check.json. About 3 min.
#   bash scripts/run.sh yade ... is not needed: source the env file of scripts/setup_yade.sh, then
#   bash tests/slurm/cluster_check.sh [WORKDIR]     (default /var/cache/yade-rolling/runs/slurm-check)
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
W=${1:-${YADE_ROLLING_CACHE:-/var/cache/yade-rolling}/runs/slurm-check}
: "${YADE_EXE:?source the env file printed by scripts/setup_yade.sh}"
# WORKDIR is emptied: only a directory this check made (its marker file inside) or a new one
case "$W" in /|/*/..|*/../*|'') echo "cluster_check.sh: refusing WORKDIR '$W'" >&2; exit 2 ;; esac
if [ -e "$W" ]; then
  [ -d "$W" ] && [ -f "$W/.cluster_check" ] || { echo "cluster_check.sh: $W exists and was not made by this check (no $W/.cluster_check): not emptied" >&2; exit 2; }
  rm -rf -- "$W"
fi
mkdir -p "$W"; touch "$W/.cluster_check"
cat > "$W/triaxial_reduced.table" <<'T'
# reduced triaxial matrix for the SLURM end-to-end check: 300 spheres to 10 % strain
model mu_r spheres strain
'C' 0.0 300 0.1
'C' 0.2 300 0.1
'A' 0.2 300 0.1
T
export OMP_NUM_THREADS=1
# the code measured, named when the run starts (yade_rolling.provenance)
commit=$(PYTHONPATH="$here/py" /usr/bin/python3 -c 'from yade_rolling import provenance; print(provenance.commit())')
t0=$SECONDS
trap 'bash "$here/tests/slurm/slurm_local.sh" stop "$W/slurm"' EXIT
eval "$(bash "$here/tests/slurm/slurm_local.sh" start "$W/slurm")"
echo "[check] local SLURM up at $((SECONDS - t0)) s"
/usr/bin/python3 "$here/scripts/cluster.py" submit "$W/triaxial_reduced.table" "$here/scripts/triaxial.py" --runs="$W/cluster" --yade="$YADE_EXE" --cpus=1 --time=00:30:00
while [ "$(ls "$W"/cluster/jobs/*/record.json 2>/dev/null | wc -l)" -lt 3 ]; do sleep 2; done
echo "[check] SLURM: 3 records at $((SECONDS - t0)) s"
/usr/bin/python3 "$here/scripts/cluster.py" status "$W/cluster"
/usr/bin/python3 "$here/scripts/cluster.py" gather "$W/cluster" --record="$W/slurm_triaxial.json"
bash "$here/tests/slurm/slurm_local.sh" stop "$W/slurm"
mkdir -p "$W/batch"
(cd "$W/batch" && YADE_ROLLING_RUNS="$W/batch/jobs" "${YADE_EXE}-batch" --jobs=2 --job-threads=1 --log="$W/batch/@.log" \
   "$W/triaxial_reduced.table" "$here/scripts/triaxial.py" > "$W/batch/out.txt" 2>&1)
echo "[check] yade-batch done at $((SECONDS - t0)) s"
/usr/bin/python3 "$here/scripts/gather.py" triaxial "$W/batch/jobs" "$W/batch_triaxial.json" "$commit"
PYTHONPATH="$here/py" /usr/bin/python3 - "$W" "$commit" "$here/records/slurm_triaxial_check.json" <<'PY'
import json, os, sys
from yade_rolling import provenance
W, commit, dst = sys.argv[1:4]
a = {r['job']: r for r in json.load(open(os.path.join(W, 'slurm_triaxial.json')))['runs']}
b = {r['job']: r for r in json.load(open(os.path.join(W, 'batch_triaxial.json')))['runs']}
skip = {'wall_time', 'cpu_time', 'started', 'finished', 'sessions', 'provenance', 'date'}
jobs = []
for job in sorted(b):
    keys = sorted(k for k in b[job] if k not in skip)
    diff = [k for k in keys if a[job].get(k) != b[job][k]]
    jobs.append(dict(job=job, compared=keys, differing=diff, phi_peak_deg=b[job]['phi_peak_deg'], phi_cs_deg=b[job]['phi_cs_deg'],
                     rows=len(b[job]['rows']), wall_slurm=a[job]['wall_time'], wall_batch=b[job]['wall_time']))
    print('[check] %s: %s (phi_cs %.2f deg)' % (job, 'equal' if not diff else 'DIFFERENT in %s' % diff, b[job]['phi_cs_deg']))
rec = provenance.stamp('bash tests/slurm/cluster_check.sh', commit, table=open(os.path.join(W, 'triaxial_reduced.table')).read(), jobs=jobs,
                      all_equal=all(not j['differing'] for j in jobs))
with open(dst, 'w') as f:
    json.dump(rec, f, indent=1)
print('[check] all equal: %s -> %s' % (rec['all_equal'], dst))
sys.exit(0 if rec['all_equal'] else 1)
PY
