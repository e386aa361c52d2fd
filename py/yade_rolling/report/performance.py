"""The report's performance tables: whole-step benchmarks, the fused loop, the contact arrays, the kernels' benchmark, instruction counts and simulated cache misses."""


def _benchmark_tables(heading, method, bench, caption, columns, row):
    """One section of benchmark tables: a heading, how it was measured, then for each scene size a
    caption(n, d) line and a table with `columns`, one row(d, variant) list of cells per variant."""
    md = [heading + '\n', method + '\n']
    for n, d in sorted(((k, v) for k, v in bench.items() if not k.startswith("_")), key=lambda kv: int(kv[0])):
        md.append(caption(n, d) + '\n')
        md.append('| ' + ' | '.join(columns) + ' |')
        md.append('|' + '---|' * len(columns))
        for v in d['ratio_to_none']:
            md.append('| ' + ' | '.join([v] + row(d, v)) + ' |')
        md.append('')
    return '\n'.join(md) + '\n'


def _rounds(d):
    """', 60 rounds of 5 steps' (', 8 rounds of 2 x 100 steps' with repeats) as bench_step.py recorded it
    (older files: the rounds only)."""
    if 'steps' in d and d.get('repeats', 1) == 1: return ', %d rounds of %d steps' % (d['rounds'], d['steps'])
    if 'steps' in d: return ', %d rounds of %d x %d steps' % (d['rounds'], d['repeats'], d['steps'])
    return ', %d rounds' % d['rounds'] if 'rounds' in d else ''


def bench_markdown(bench, title='', explained=False):
    """Table of the whole-step benchmark (bench/bench_step.py output), if it was run; explained: an
    earlier section of the report already says how it was measured."""
    def row(d, v):
        rest = '%.3f' % sum(ms for e, ms in d['engine_ms_per_step'][v].items() if e != 'InteractionLoop') if 'engine_ms_per_step' in d else '—'
        quartiles = '%.3f-%.3f' % tuple(d['ratio_quartiles'][v]) if 'ratio_quartiles' in d else '—'
        return ['%.3f' % d['ms_per_step'][v], '%.3f' % d['ratio_to_none'][v], quartiles, '%.3f' % d['loop_ms_per_step'][v],
                '%.3f' % d['loop_ratio_to_none'][v], rest]
    return _benchmark_tables(
        '## Cost per step%s (whole YADE steps, same scene, same Δt)' % title,
        'Measured as the first "Cost per step" section above says.' if explained else
        'Measured by `yade -n -j1 -x bench/bench_step.py --n=10000` (`-j2 ... --out=results/bench_step_2threads.json` for 2 threads, '
        '`--scaling --out=results/bench_scaling.json` for the growth with size): a dense hexagonal packing in a rigid box settling under '
        'gravity; every law in a YADE scene of its own, built once from the same positions, and rounds that visit the scenes in turn '
        '(forwards, then backwards), timing a few steps of each (their number under each table), so that the laws compared are timed '
        'within a second of each other, not minutes apart; steps are run by `O.step()`, whose time is exact (`O.run(n, True)` waits in 40 ms sleeps). Ratios are medians over '
        'rounds of the ratio to that round\'s no-rolling time, with the quartiles of those round ratios (half the rounds fall between '
        'them). The laws differ only in the InteractionLoop; the rest of the step (NewtonIntegrator above all) is given to show that it '
        'is the same for every law, up to where each scene\'s memory lies. '
        'Ratio to Law2_ScGeom_FrictPhys_CundallStrack (no rolling); `cohfrict` is YADE\'s '
        'Law2_ScGeom6D_CohFrictPhys_CohesionMoment with rolling resistance on.',
        bench, lambda n, d: '**%s spheres, %d contacts, Δt = %.3g s, %d thread(s)%s**' % (n, d['contacts'], d['dt'], d['threads'], _rounds(d)),
        ['law', 'ms per step', 'ratio to no rolling', 'its quartiles over rounds', 'InteractionLoop ms per step', 'its ratio', 'other engines ms per step'],
        row)


def fused_markdown(steps, scenarios=None, saved_states=None):
    """The fused contact loop from its committed records: `steps` {threads: bench_step.py
    --scaling output with variants none, C and C-fused}, `scenarios` (bench/fused_scenarios.py) and
    `saved_states` {threads: bench/fused_ab.py output}."""
    md = ['## Fused contact loop (FusedInteractionLoop) — record\n',
          'Whole YADE steps of bench_step.py\'s settling packing at each size: YADE\'s linear law under `InteractionLoop` (no rolling), '
          'type C under `InteractionLoop`, and type C with the same functors under `FusedInteractionLoop` (the same trajectory, bit for '
          'bit with one thread, tested). Ratios are medians over rounds of the ratio within a round, as in the cost tables. The target '
          'is C fused at most 0.5 x the no-rolling step at 10,000 spheres.\n']
    for threads, rec in sorted(steps.items()):
        pv = rec.get('_provenance', {})
        md.append('**%s thread(s)** (`%s`, commit %s, %s, load average %.1f while measured)\n'
                  % (threads, pv.get('command', '?'), pv.get('commit', '?'), pv.get('date', '?'), pv.get('load_average', float('nan'))))
        md += ['| spheres | contacts (no rolling) | no rolling ms/step | C ms/step | C fused ms/step | C fused / C | C fused / no rolling | C fused: whole step per contact [ns] |',
               '|---|---|---|---|---|---|---|---|']
        for n, d in sorted(((k, v) for k, v in rec.items() if not k.startswith('_')), key=lambda kv: int(kv[0])):
            ms, r = d['ms_per_step'], d['ratio_to_none']
            if 'C-fused' not in ms:
                continue
            md.append('| %s | %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.0f |' % (n, d['contacts'], ms['none'], ms['C'], ms['C-fused'],
                      r['C-fused'] / r['C'], r['C-fused'], 1e6 * ms['C-fused'] / d['contacts']))
        md.append('')
    if scenarios:
        pv = scenarios.get('_provenance', {})
        md.append('**The scenarios on it** (`%s`, commit %s, %s, load average %.1f): the sandpile and the triaxial test (sizes and '
                  'simulated spans in the command: the whole run of each, with its Python sampling and checks), each run under both loops in turn; "same" means the recorded results (heights and final positions; stress '
                  'path) are equal bit for bit.\n' % (pv.get('command', '?'), pv.get('commit', '?'), pv.get('date', '?'), pv.get('load_average', float('nan'))))
        md += ['| scenario | class | same results | InteractionLoop wall [s] | fused wall [s] | speed-up |', '|---|---|---|---|---|---|']
        for case in ('sandpile', 'triaxial'):
            for m, d in sorted(scenarios.get(case, {}).items()):
                md.append('| %s | %s | %s | %.1f | %.1f | %.2f x |' % (case, m, 'yes' if d['same'] else '**no**', d['wall_s_interaction_loop'],
                                                                  d['wall_s_fused'], d['speedup']))
        md.append('')
    if saved_states:
        md.append('**On the long runs\' saved states** (`bench/fused_ab.py`): a checkpoint of the full-size run loaded, its Python '
                  'engines dropped, then stepped in alternating rounds with `InteractionLoop` and `FusedInteractionLoop` swapped in '
                  'place (the same functors); medians over rounds of the ratio within a round. Whole-run wall times (above) scatter '
                  'between consecutive runs on this machine by more than the gain; these ratios do not.\n')
        md += ['| state | threads | bodies | contacts | InteractionLoop ms/step | fused ms/step | fused / InteractionLoop (quartiles) | the loop alone |',
               '|---|---|---|---|---|---|---|---|']
        for threads, rec in sorted(saved_states.items()):
            for name, d in sorted((k, v) for k, v in rec.items() if not k.startswith('_')):
                md.append('| %s | %d | %d | %d | %.3f | %.3f | %.3f (%.3f–%.3f) | %.3f |' % (
                    name, threads, d['bodies'], d['contacts'], d['ms_per_step']['InteractionLoop'], d['ms_per_step']['FusedInteractionLoop'],
                    d['fused_over_interaction_loop'], d['quartiles'][0], d['quartiles'][1], d['loop_fused_over_interaction_loop']))
        md.append('')
        for threads, rec in sorted(saved_states.items()):
            pv = rec.get('_provenance', {})
            md.append('%d thread(s): `%s`, commit %s, %s, load average %.1f.' % (threads, pv.get('command', '?'), pv.get('commit', '?'),
                                                                               pv.get('date', '?'), pv.get('load_average', float('nan'))))
        md.append('')
    return '\n'.join(md) + '\n'


def _contact_arrays_record(name, rec, labels):
    pv = rec.get('_provenance', {})
    md = ['From %s (`%s`, commit %s, %s, load average %.1f):\n'
          % (name, pv.get('command', '?'), pv.get('commit', '?'), pv.get('date', '?'), pv.get('load_average', float('nan')))]
    for n, d in sorted(((k, v) for k, v in rec.items() if not k.startswith('_')), key=lambda kv: int(kv[0])):
        counts = d.get('fused_loop_counts', {}).get('C-arrays', {})
        md.append('**%s spheres, %s thread(s)**, %s interactions, %s of them stepped from rows\n'
                  % (n, d.get('threads', '?'), counts.get('interactions', '?'), counts.get('arrays', '?')))
        md += ['| variant | ms per step | ratio to no rolling | quartiles | loop alone, ratio |', '|---|---|---|---|---|']
        for v in ('none', 'C', 'C-fused', 'C-arrays'):
            if v in d['ms_per_step']:
                q = d['ratio_quartiles'][v]
                md.append('| %s | %.3f | %.3f | %.3f–%.3f | %.3f |' % (labels[v], d['ms_per_step'][v], d['ratio_to_none'][v], q[0], q[1],
                                                                    d['loop_ratio_to_none'][v]))
        md.append('')
    return md


def contact_arrays_markdown(records, scenarios=()):
    """FusedInteractionLoop.contactArrays from its committed records: `records` [(name, record)] of
    bench/bench_step.py with the variants none, C, C-fused and C-arrays (whole step and loop, against
    the no-rolling law), each tabled, and `scenarios`, records of bench/fused_scenarios.py --arrays=1
    (the sandpile without and with the arrays), each tabled."""
    labels = {'none': 'linear law (no rolling), InteractionLoop', 'C': 'type C, InteractionLoop', 'C-fused': 'type C, FusedInteractionLoop',
              'C-arrays': 'type C, FusedInteractionLoop with contactArrays'}
    md = ['## Contact arrays (FusedInteractionLoop.contactArrays) — record\n',
          'Type C contacts between two spheres stepped from rows of the loop\'s own (the same trajectory bit for bit, tested). '
          'Ratios are medians over rounds of the ratio within a round, quartiles in brackets. Issue 39\'s target is C at most '
          '0.5 x the no-rolling step at 10,000 spheres with one thread.\n']
    for name, rec in records:
        md += _contact_arrays_record(name, rec, labels)
    for pile in scenarios:
        pv = pile.get('_provenance', {})
        md.append('**The sandpile on it** (`%s`, commit %s, %s, load average %.1f): the whole reduced run under FusedInteractionLoop '
                  'without and with the arrays, in turn; "same" means heights and final positions equal bit for bit.\n'
                  % (pv.get('command', '?'), pv.get('commit', '?'), pv.get('date', '?'), pv.get('load_average', float('nan'))))
        md += ['| class | same results | without arrays wall [s] | with arrays wall [s] | speed-up |', '|---|---|---|---|---|']
        for m, d in sorted(pile.get('sandpile', {}).items()):
            md.append('| %s | %s | %.1f | %.1f | %.2f x |' % (m, 'yes' if d['same'] else '**no**', d['wall_s_interaction_loop'], d['wall_s_fused'], d['speedup']))
        md.append('')
    return '\n'.join(md) + '\n'


# what each Google Benchmark of bench/kernel_bench.cpp times (the kernel alone, no YADE)
KERNEL_BENCHMARKS = {
    'A/plain': 'type A, directional constant torque',
    'A/limiter': 'type A with the one-step limiter (limitToStep)',
    'B/objective': 'type B with the default speed R_r|omega_t|',
    'B/radiusWeighted': 'type B with the radius-weighted speed',
    'C/spring_only': 'type C, spring and cap (eta_r = 0)',
    'C/with_dashpot': 'type C with the dashpot',
    'C/with_dashpot_twisting': 'type C with the dashpot and twisting',
    'D': 'type D, its two torques by two scalar calls',
    'Dpair': 'type D as the law computes them (both in one call, SSE2 lanes)',
}


def kernels_markdown(data):
    """Table of the kernel benchmark (build/kernel_bench --benchmark_out=... --benchmark_out_format=json)."""
    md = ['## Kernels: ns per contact update (Google Benchmark, no YADE)\n',
          'Measured by `build/kernel_bench --benchmark_min_time=0.3 --benchmark_out=results/kernel_bench.json '
          '--benchmark_out_format=json` (`bash scripts/run.sh bench` runs it): each kernel over 4096 contacts\' worth of '
          'spins and normals, the time per contact update.\n']
    ctx = data.get('context', {})
    if ctx:
        md.append('**%s CPU(s) at %s MHz, %s**\n' % (ctx.get('num_cpus', '?'), ctx.get('mhz_per_cpu', '?'), ctx.get('date', '')))
    md += ['| kernel | what | ns per contact update |', '|---|---|---|']
    for b in data['benchmarks']:
        name = b['name'].split('/min_time')[0]
        if b.get('run_type', 'iteration') != 'iteration' or 'items_per_second' not in b:
            continue
        md.append('| %s | %s | %.2f |' % (name, KERNEL_BENCHMARKS.get(name, ''), 1e9 / b['items_per_second']))
    return '\n'.join(md) + '\n\n'


def instructions_markdown(bench, source=None):
    """Table of the instruction counts (bench/bench_instructions.sh output; `source`: the committed
    record it was read from, whose command, commit and date are stated)."""
    pv = bench.get('_provenance')
    made = (' Read from `%s` (`%s`, commit %s, %s); `hertz-*` are the Hertz-Mindlin family, whose ratios are to the linear '
            'law: divide by `hertz-none`\'s for the cost over Mindlin alone.' % (source, pv['command'], pv['commit'], pv['date'])) if source and pv else ''
    return _benchmark_tables(
        '## Instructions per step (callgrind; repeatable on a busy machine)' + (' — record' if source else ''),
        made + ' Measured by `bash bench/bench_instructions.sh --n=3000`: the packing of the timed benchmark, 20 steps after 20 of '
        'warm-up, all engines counted by valgrind\'s callgrind. Instructions are not seconds (memory traffic is not in them), '
        'but they do not move with the load of the machine, so they resolve differences of a per cent: `A-bare` and `C-bare` '
        'are the laws with their optional effects compiled out, to be compared with `A` and `C-nodashpot`, which have them '
        'switched off.',
        bench, lambda n, d: '**%s spheres, %d contacts, %d steps counted**' % (n, d['contacts'], d['steps']),
        ['law', 'instructions per step', 'ratio to no rolling', 'extra instructions per contact'],
        lambda d, v: ['%.4g' % d['instructions_per_step'][v], '%.4f' % d['ratio_to_none'][v], '%.0f' % d['instructions_per_contact_over_none'][v]])


def cache_markdown(bench):
    """Table of the simulated cache misses (bench/bench_instructions.sh --cache output), if it was run."""
    return _benchmark_tables(
        '## Memory traffic per step (callgrind\'s cache model; repeatable on a busy machine)',
        'Measured by `bash bench/bench_instructions.sh --cache --n=10000 --steps=10`: as the instruction counts, with valgrind simulating '
        'the caches. The cycle estimate is callgrind\'s usual one, instructions + 10 x L1 misses + 100 x last-level misses: a model '
        '(hardware prefetch hides part of the misses), but one that does not move with the load of the machine, unlike the timings.',
        bench, lambda n, d: '**%s spheres, %d contacts, %d steps counted; %s**' % (n, d['contacts'], d['steps'], d.get('cache_model', '')),
        ['law', 'instructions: ratio to no rolling', 'L1 misses per step', 'last-level misses per step', 'extra last-level misses per contact',
         'cycle estimate: ratio to no rolling'],
        lambda d, v: ['%.4f' % d['ratio_to_none'][v], '%.4g' % d['l1_misses_per_step'][v], '%.4g' % d['ll_misses_per_step'][v],
                      '%.2f' % d['ll_misses_per_contact_over_none'][v], '%.4f' % d['cycle_estimate_ratio_to_none'][v]])
