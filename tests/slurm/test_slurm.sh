#!/usr/bin/env bash
# A table through a real SLURM (Debian's slurmctld, slurmd and munge, single node, started in a
# temporary directory by tests/slurm/slurm_local.sh and stopped by their checked pids): scripts/cluster.py submits a three-line table of tiny
# checkpointed sandpile jobs as a requeueable array; one task is killed mid-run (scancel --signal=KILL)
# and requeued (scontrol requeue); every task ends with a record, equal to the one yade-batch writes for
# the same table: bit for bit for the tasks left alone, and for the killed one bit for bit up to its
# checkpoint and to round-off just after it (as tests/batch/test_resume.sh checks a resumed job).
# Usage: test_slurm.sh YADE_EXE
set -euo pipefail
yade=$1
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d /tmp/yr-slurm.XXXXXX)
t0=$SECONDS
stamp() { printf '[slurm-test %4d s] %s\n' $((SECONDS - t0)) "$*"; }
# SLURM's own cancel, then slurm_local.sh's stop (the daemons by their checked pids, the job
# processes by this cluster's SLURM_CONF); yade-batch below runs in the foreground of this shell
cleanup() {
  [ -n "${SLURM_CONF:-}" ] && scancel --full --quiet --user=root 2>/dev/null || true
  bash "$here/tests/slurm/slurm_local.sh" stop "$work/slurm" || true
  rm -rf "$work"
}
trap cleanup EXIT

# ---- munge and a one-node cluster, everything under $work/slurm ---------------------------------
conf=$(bash "$here/tests/slurm/slurm_local.sh" start "$work/slurm") || { echo "0 passed, 1 failed"; exit 1; }
eval "$conf"
stamp "SLURM up: slurmctld, slurmd, munged ($(sinfo -h -o '%N, %c CPUs'))"

# ---- the table, submitted ------------------------------------------------------------------------
cat > "$work/tiny.table" <<'EOF'
# three tiny checkpointed sandpiles (scripts/sandpile_full.py)
model seed discs flowTime checkpointEvery sampleEvery
'C' 3 40 1.2 0.05 0.005
'A' 4 40 1.2 0.05 0.005
'C' 5 40 1.2 0.05 0.005
EOF
runs="$work/cluster"
/usr/bin/python3 "$here/scripts/cluster.py" submit "$work/tiny.table" "$here/scripts/sandpile_full.py" --runs="$runs" --yade="$yade" --cpus=1 \
  | tee "$work/submit.out"
job=$(sed -n 's/^submitted job \([0-9]*\):.*/\1/p' "$work/submit.out")
[ -n "$job" ] || { echo "no job id"; echo "0 passed, 1 failed"; exit 1; }
stamp "submitted job $job (3 tasks)"
# task 1 (table line 4) killed once its job has two checkpoints, then requeued
victim="$runs/jobs/A-seed4-n40-t1.2-s0.005"
ckpts=0 deadline=$((SECONDS + 240))
while [ $SECONDS -lt $deadline ]; do
  ckpts=$(ls "$victim"/ckpt-*.json 2>/dev/null | wc -l || true)
  [ "$ckpts" -ge 2 ] && break
  sleep 0.1
done
[ "$ckpts" -ge 2 ] || { /usr/bin/python3 "$here/scripts/cluster.py" status "$runs"; tail -n 5 "$runs"/logs/*; echo "0 passed, 1 failed"; exit 1; }
[ ! -f "$victim/record.json" ] || { echo "the task ended before it could be killed"; echo "0 passed, 1 failed"; exit 1; }
scancel --signal=KILL "${job}_1"
stamp "killed task ${job}_1 mid-run (its job's newest checkpoint: step $(ls "$victim"/ckpt-*.json | sed 's/.*ckpt-\([0-9]*\).json/\1/' | sort -n | tail -1))"
for _ in $(seq 200); do
  state=$(scontrol -o show job "${job}_1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  case "$state" in RUNNING|COMPLETING) sleep 0.2 ;; *) break ;; esac
done
stamp "task ${job}_1 is $state"
scontrol requeue "${job}_1"
stamp "requeued task ${job}_1"
/usr/bin/python3 "$here/scripts/cluster.py" status "$runs"
deadline=$((SECONDS + 400))
while [ $SECONDS -lt $deadline ] && [ "$(ls "$runs"/jobs/*/record.json 2>/dev/null | wc -l)" -lt 3 ]; do sleep 0.2; done
/usr/bin/python3 "$here/scripts/cluster.py" status "$runs" | tee "$work/status.out"
[ "$(ls "$runs"/jobs/*/record.json 2>/dev/null | wc -l)" = 3 ] || { tail -n 5 "$runs"/logs/*; echo "0 passed, 1 failed"; exit 1; }
grep -q "resumed from" "$runs/logs/line4.log" || { echo "the requeued task did not resume"; cat "$runs/logs/line4.log"; echo "0 passed, 1 failed"; exit 1; }
stamp "all 3 records written; the requeued task resumed ($(grep -o 'resumed from [^ ]*' "$runs/logs/line4.log"))"
/usr/bin/python3 "$here/scripts/cluster.py" gather "$runs" --record="$work/gathered"
# a second submission of the same table while nothing runs: every task only reports its record
/usr/bin/python3 "$here/scripts/cluster.py" submit "$work/tiny.table" "$here/scripts/sandpile_full.py" --runs="$runs" --yade="$yade" >/dev/null
for _ in $(seq 600); do [ -z "$(squeue -h)" ] && break; sleep 0.2; done
stamp "resubmitted: every task reported its record ($(grep -c 'finished\|record' "$runs/logs/line3.log") report lines in line 3's log)"

# ---- the same table under yade-batch, and the records compared -----------------------------------
mkdir -p "$work/batch"
(cd "$work/batch" && YADE_ROLLING_RUNS="$work/batch/jobs" "${yade}-batch" --jobs=2 --job-threads=1 --log="$work/batch/@.log" \
   "$work/tiny.table" "$here/scripts/sandpile_full.py" >"$work/batch/batch.out" 2>&1) || { cat "$work/batch/batch.out"; echo "0 passed, 1 failed"; exit 1; }
stamp "yade-batch ran the same table"
/usr/bin/python3 - "$runs/jobs" "$work/batch/jobs" "$runs/logs/line4.log" <<'PY'
import json, os, re, sys
slurm, batch, log = sys.argv[1:4]
series = ('t', 'height', 'kinetic')
for job in sorted(os.listdir(batch)):
    a = json.load(open(os.path.join(batch, job, 'record.json')))
    b = json.load(open(os.path.join(slurm, job, 'record.json')))
    if job != 'A-seed4-n40-t1.2-s0.005':
        # left alone: the record is yade-batch's, bit for bit (wall times, dates and provenance aside)
        same = {k: a[k] == b[k] for k in a if k not in ('wall_time', 'started', 'finished', 'sessions', 'provenance')}
        assert all(same.values()), (job, [k for k, v in same.items() if not v])
        print('%s: the record is yade-batch\'s, bit for bit (%d samples)' % (job, len(a['t'])))
        continue
    t_resume = float(re.search(r'resumed from .* \(t = ([0-9.]+) s\)', open(log).read()).group(1))
    assert len(a['t']) == len(b['t']) and max(abs(x - y) for x, y in zip(a['t'], b['t'])) < 1e-9
    before = [i for i, t in enumerate(a['t']) if t <= t_resume + 1e-6]
    after = [i for i, t in enumerate(a['t']) if t > t_resume + 1e-6]
    assert before and after, (t_resume, a['t'])
    for s in series[1:]:
        assert [a[s][i] for i in before] == [b[s][i] for i in before], s
    k = after[0]
    rel = abs(a['kinetic'][k] - b['kinetic'][k]) / abs(a['kinetic'][k])
    assert rel < 1e-9, rel
    assert len(b['sessions']) == 2, b['sessions']
    print('%s (killed, requeued): resumed at t = %.3f s; bit for bit before, kinetic energy %.2g relative at the first sample after' % (job, t_resume, rel))
PY
stamp "records compared"
echo "1 passed, 0 failed"
