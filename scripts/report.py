# The main job: every rolling-resistance class on Cases 0, 1, 2 (2D and 3D) and the reduced sandpile,
# then the report. Run: scripts/run.sh report [--out DIR] [--full-sandpile] [--no-sandpile] [--quick]
#   or, with YADE set up: yade -n -x scripts/report.py [same options]
import argparse
import os
import sys
import time

import glob
import json

from yade_rolling import accuracy, report, sandpile

ap = argparse.ArgumentParser(prog='report.py')
ap.add_argument('--out', default='results', help='output folder (default: results)')
ap.add_argument('--full-sandpile', action='store_true', help='about 3000 discs and 50 s of flow (hours)')
ap.add_argument('--no-sandpile', action='store_true')
ap.add_argument('--sandpile-discs', type=int, default=300)
ap.add_argument('--sandpile-time', type=float, default=4.0, help='simulated flow time [s]')
ap.add_argument('--no-accuracy', action='store_true', help='skip the accuracy-cost sweep')
ap.add_argument('--quick', action='store_true', help='3D only, fewer bisection steps, tiny sandpile (for tests)')
ap.add_argument('--records', default='records', help='the committed measured records (default: records, from the checkout root, where scripts/run.sh runs)')
args = ap.parse_args(sys.argv[1:])

t0 = time.time()
spec = None
if not args.no_sandpile:
    spec = sandpile.SandpileSpec(n_discs=3000, t_flow=50.0) if args.full_sandpile else \
        sandpile.SandpileSpec(n_discs=args.sandpile_discs, t_flow=args.sandpile_time)
    if args.quick:
        spec = sandpile.SandpileSpec(n_discs=60, t_flow=0.6)
os.makedirs(args.out, exist_ok=True)   # (the records' figures are written into it before the report)
results = report.run_suite(dims=('3D',) if args.quick else ('2D', '3D'), sandpile_spec=spec,
                           case0_iterations=6 if args.quick else 10,
                           hertz_models=('C', 'moment') if args.quick else report.HERTZ_SUITE)
extra_md, extra_figs = '', []
if not (args.quick or args.no_accuracy):
    report.log('accuracy-cost sweep (dt from 0.03x to 5x the stable step)')
    rows, erows = accuracy.dt_sweep(), accuracy.epsd_sweep()
    with open(os.path.join(args.out, 'accuracy_cost.json'), 'w') as f:
        json.dump(dict(dt_sweep=rows, epsd_sweep=erows), f, indent=1)
    fig = accuracy.figure(rows, args.out)
    extra_md, extra_figs = accuracy.markdown(rows, erows, fig), [fig]
kernels = os.path.join(args.out, 'kernel_bench.json')
if os.path.exists(kernels):        # written by build/kernel_bench (scripts/run.sh bench)
    extra_md += report.kernels_markdown(json.load(open(kernels)))
explained = False   # the method of the timed tables is told once, in the first of them
for name, title in (('bench_step.json', ', 1 thread'), ('bench_step_2threads.json', ', 2 threads'), ('bench_scaling.json', ': growth with size')):
    bench = os.path.join(args.out, name)
    if os.path.exists(bench):   # written by bench/bench_step.py (a benchmark, not part of this run)
        extra_md += report.bench_markdown(json.load(open(bench)), title, explained)
        explained = True
instructions = os.path.join(args.out, 'bench_instructions.json')
if os.path.exists(instructions):   # written by bench/bench_instructions.sh
    extra_md += report.instructions_markdown(json.load(open(instructions)))
# the committed instruction-count record (the scorecard's cost column, and its table)
if os.path.exists(os.path.join(args.records, 'instructions.json')):
    extra_md += report.instructions_markdown(json.load(open(os.path.join(args.records, 'instructions.json'))), 'records/instructions.json')
# every committed instruction count: the scorecard takes each cost from the newest that counts it
record_instructions = [dict(json.load(open(p)), _record='records/' + os.path.basename(p))
                       for p in sorted(glob.glob(os.path.join(args.records, '*instructions*.json')))]
# the fused contact loop's committed records (bench/bench_step.py --scaling, bench/fused_scenarios.py, bench/fused_ab.py)
def by_threads(stem):
    """{threads: record} of records/<stem>.json (1 thread) and <stem>_2threads.json, those present."""
    paths = {1: os.path.join(args.records, stem + '.json'), 2: os.path.join(args.records, stem + '_2threads.json')}
    return {threads: json.load(open(p)) for threads, p in paths.items() if os.path.exists(p)}


fused_steps = by_threads('fused_step')
if fused_steps:
    scen = os.path.join(args.records, 'fused_scenarios.json')
    extra_md += report.fused_markdown(fused_steps, json.load(open(scen)) if os.path.exists(scen) else None, by_threads('fused_ab') or None)
# the contact arrays' records, each tabled, oldest first
arrays = sorted((('records/' + os.path.basename(p), json.load(open(p))) for p in glob.glob(os.path.join(args.records, 'bench_step_arrays*.json'))),
                key=lambda r: r[1].get('_provenance', {}).get('date', ''))
if arrays:
    piles = sorted((json.load(open(p)) for p in glob.glob(os.path.join(args.records, 'sandpile_arrays*.json'))),
                   key=lambda r: r.get('_provenance', {}).get('date', ''))
    extra_md += report.contact_arrays_markdown(arrays, scenarios=piles)
cache = os.path.join(args.out, 'bench_cache.json')
if os.path.exists(cache):          # written by bench/bench_instructions.sh --cache
    extra_md += report.cache_markdown(json.load(open(cache)))
# the full-size sandpile from its committed record (never re-run here); yade -x gives no usable
# __file__ (it is yade's own path), so the records are found from the working directory
full_records = report.load_sandpile_records(os.path.join(args.records, 'sandpile_full'))
full_md, full_figs = report.sandpile_full_markdown(full_records, args.out)
extra_md += full_md
extra_figs = list(extra_figs) + full_figs
sweep_path = os.path.join(args.records, 'sandpile_mu_r.json')
if os.path.exists(sweep_path):   # written by scripts/run.sh sweep
    sweep_md, sweep_figs = report.sweep_markdown(json.load(open(sweep_path)), args.out)
    extra_md += sweep_md
    extra_figs += sweep_figs
triaxial_path = os.path.join(args.records, 'triaxial.json')
if os.path.exists(triaxial_path):   # written by scripts/run.sh triaxial
    noise_path = os.path.join(args.records, 'triaxial_noise.json')   # written by bench/triaxial_noise.py
    tri_md, tri_figs = report.triaxial_markdown(json.load(open(triaxial_path)), args.out,
                                                json.load(open(noise_path)) if os.path.exists(noise_path) else None,
                                                report.batch_jobs('scripts/triaxial.table'))
    extra_md += tri_md
    extra_figs += tri_figs
repose_path = os.path.join(args.records, 'repose.json')
if os.path.exists(repose_path):   # written by scripts/run.sh repose
    rep_md, rep_figs = report.repose_markdown(json.load(open(repose_path)), args.out)
    extra_md += rep_md
    extra_figs += rep_figs
searches = sorted(glob.glob(os.path.join(args.records, 'calibrations', '*.json')))
if searches:   # written by scripts/calibrate.py --out (records/README.md)
    extra_md += report.searches_markdown([json.load(open(p)) for p in searches])
hold_path = os.path.join(args.records, 'hold_threshold.json')
if os.path.exists(hold_path):    # written by bench/hold_threshold.py
    extra_md += report.hold_markdown(json.load(open(hold_path)))
peers_hertz_path = os.path.join(args.records, 'peers_hertz.json')
if os.path.exists(peers_hertz_path):   # written by bench/peers_hertz.py (scripts/run.sh peers)
    extra_md += report.peers_hertz_markdown(json.load(open(peers_hertz_path)))
peers_path = os.path.join(args.out, 'peers.json')
if os.path.exists(peers_path):   # written by scripts/run.sh peers
    extra_md += report.peers_markdown(json.load(open(peers_path)))
cost_path = os.path.join(args.out, 'peers_cost.json')
if os.path.exists(cost_path):    # written by scripts/run.sh peers (bench/peers_cost.py)
    ours_path = os.path.join(args.out, 'peers_yade_step.json')
    extra_md += report.peers_cost_markdown(json.load(open(cost_path)), json.load(open(ours_path)) if os.path.exists(ours_path) else None)
report.write(results, args.out, extra_md, extra_figs, full_facts=report.sandpile_full_facts(full_records) if full_records else None,
             instructions=record_instructions)
report.log('report written to %s/report.md and report.html in %.0f s' % (os.path.abspath(args.out), time.time() - t0))
os._exit(0)
