# The whole-step cost in LIGGGHTS and LAMMPS (issue 16): bench_step.py's settled packing exported to
# both codes, each code's time per step with its rolling models as a ratio to the same code's
# no-rolling step, in interleaved rounds, on 1 and 2 MPI ranks -> results/peers_cost.json.
#   python3 bench/peers_cost.py POSITIONS.json DT --kr-factor=F [--rounds=3] [--steps=500] [--out=results/peers_cost.json]
# POSITIONS.json: bench_step.py --positions=... (the settled spheres, x y z r); DT: its time step [s].
# Run by `bash scripts/run.sh peers` after the accuracy cases. Plain python: no YADE in this process.
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling import provenance  # noqa: E402

R = 0.005
E, POISSON, MU_S, MU_R, ETA_R, DENSITY = 1e7, 0.3, 0.8, 0.2, 0.3, 1056.0   # bench_step.py's Params


def box(pts):
    """The rigid box of bench_step.py: flush with the packing (same overlap as between spheres)."""
    lo = [min(c[k] for c in pts) - R + 2e-4 * R for k in range(3)]
    hi = [max(c[k] for c in pts) + R - 2e-4 * R for k in range(3)]
    return lo, hi


def data_file(pts, path, style):
    lo, hi = box(pts)
    pad = [0.5 * (h - l) for l, h in zip(lo, hi)]
    with open(path, 'w') as f:
        f.write('yade-rolling packing (%s)\n\n%d atoms\n1 atom types\n\n' % (style, len(pts)))
        for k, ax in enumerate('xyz'):
            f.write('%r %r %slo %shi\n' % (lo[k] - pad[k], hi[k] + pad[k] + (1.0 if ax == 'z' else 0.0), ax, ax))
        f.write('\nAtoms\n\n')
        for i, (x, y, z, r) in enumerate(pts):
            f.write('%d 1 %r %r %r %r %r\n' % (i + 1, 2 * r, DENSITY, x, y, z))   # id type diameter density x y z
    return lo, hi


def liggghts_input(data, lo, hi, model, dt, steps, kr_factor=None):
    kn, kt = E * R, POISSON * E * R
    rolling = '' if model == 'none' else ' rolling_friction %s' % model
    contact = 'model hooke/stiffness tangential history%s' % rolling
    lines = ['atom_style granular', 'atom_modify map array', 'boundary f f f', 'newton off', 'communicate single vel yes', 'units si',
             'read_data %s' % data, 'neighbor %r bin' % (0.1 * R), 'neigh_modify delay 0',
             'fix p0 all property/global kn peratomtypepair 1 %r' % kn, 'fix p1 all property/global kt peratomtypepair 1 %r' % kt,
             'fix p2 all property/global gamman peratomtypepair 1 0', 'fix p3 all property/global gammat peratomtypepair 1 0',
             'fix p4 all property/global coefficientFriction peratomtypepair 1 %r' % MU_S,
             'fix p5 all property/global coefficientRollingFriction peratomtypepair 1 %r' % MU_R,
             'fix p6 all property/global coefficientRollingViscousDamping peratomtypepair 1 %r' % ETA_R,
             'pair_style gran %s' % contact, 'pair_coeff * *', 'timestep %r' % dt, 'fix gravi all gravity 9.81 vector 0.0 0.0 -1.0']
    for k, ax in enumerate('xyz'):
        for side, pos in (('lo', lo[k]), ('hi', hi[k])):
            lines.append('fix w%s%s all wall/gran %s primitive type 1 %splane %r' % (ax, side, contact, ax, pos))
    lines += ['fix integr all nve/sphere', 'thermo %d' % steps, 'run 20', 'run %d' % steps]
    return '\n'.join(lines) + '\n'


def lammps_input(data, lo, hi, model, dt, steps, kr_factor):
    kn, kt = E * R, POISSON * E * R
    m = DENSITY * 4.0 / 3.0 * math.pi * R ** 3
    reff = R / 2
    kr = kr_factor * kn * MU_R ** 2 * reff ** 2                 # our C's rule for an equal pair (its factor: the module's)
    ir = 1.4 * m * R * R / 2                                      # I + m r^2 of both spheres in series
    cr = ETA_R * 2 * math.sqrt(ir * kr)
    contact = 'hooke %r 0.0 tangential linear_history %r 0.0 %r' % (kn, kt, MU_S)
    if model == 'sds':
        contact += ' rolling sds %r %r %r' % (kr / reff ** 2, cr / reff ** 2, MU_R)
    lines = ['units si', 'atom_style sphere', 'atom_modify map array', 'boundary f f f', 'comm_modify vel yes',
             'read_data %s' % data, 'neighbor %r bin' % (0.1 * R), 'neigh_modify delay 0', 'pair_style granular',
             'pair_coeff * * %s' % contact, 'timestep %r' % dt, 'fix gravi all gravity 9.81 vector 0.0 0.0 -1.0', 'fix integr all nve/sphere']
    for k, ax in enumerate('xyz'):
        lines.append('fix w%s all wall/gran granular %s %splane %r %r' % (ax, contact, ax, lo[k], hi[k]))
    lines += ['thermo %d' % steps, 'run 20', 'run %d' % steps]
    return '\n'.join(lines) + '\n'


def loop_time(exe, inp, ranks, workdir):
    """Seconds of the last `run` (the timed one), from the code's 'Loop time of T on P procs for N steps'."""
    cmd = [exe, '-in', inp, '-log', 'none']
    if ranks > 1:
        cmd = ['mpirun', '--allow-run-as-root', '--oversubscribe', '-np', str(ranks)] + cmd
    r = subprocess.run(([shutil.which('stdbuf'), '-o0'] if shutil.which('stdbuf') else []) + cmd, capture_output=True, text=True,
                       timeout=1800, cwd=workdir)
    times = re.findall(r'Loop time of ([0-9.eE+-]+) on (\d+) procs? for (\d+) steps', r.stdout)
    if r.returncode != 0 or len(times) < 2:
        errors = [line for line in (r.stdout + r.stderr).splitlines() if 'ERROR' in line]
        raise RuntimeError('%s failed on %s: %s' % (os.path.basename(exe), inp, '; '.join(errors) or (r.stdout + r.stderr)[-1500:]))
    t, _, n = times[-1]
    return float(t) / int(n)


def main():
    pos_file, dt = sys.argv[1], float(sys.argv[2])
    opt = dict(a[2:].split('=', 1) for a in sys.argv[3:] if a.startswith('--') and '=' in a)
    rounds, steps, out = int(opt.get('rounds', 3)), int(opt.get('steps', 500)), opt.get('out', 'results/peers_cost.json')
    if 'kr-factor' not in opt:   # (the module's rule, Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRuleFactor: bench_step.py records it)
        sys.exit('peers_cost.py: --kr-factor= is needed, the k_r rule factor of our type C (bench_step.py records it as kr_stiffness_rule_factor)')
    kr_factor = float(opt['kr-factor'])
    pts = [tuple(p) for p in json.load(open(pos_file))]
    work = tempfile.mkdtemp(prefix='peers_cost_')
    codes = {}
    if shutil.which('liggghts'):
        codes['LIGGGHTS'] = (shutil.which('liggghts'), liggghts_input, ('none', 'cdt', 'epsd'))
    if shutil.which('lmp'):
        codes['LAMMPS'] = (shutil.which('lmp'), lammps_input, ('none', 'sds'))
    result = provenance.stamp('bash scripts/run.sh peers', spheres=len(pts), dt=dt, steps=steps, rounds=rounds, codes={})
    for code, (exe, make, models) in codes.items():
        data = os.path.join(work, code + '.data')
        lo, hi = data_file(pts, data, code)
        inputs = {}
        for model in models:
            inputs[model] = os.path.join(work, '%s_%s.in' % (code, model))
            with open(inputs[model], 'w') as f:
                f.write(make(data, lo, hi, model, dt, steps, kr_factor))
        for ranks in (1, 2):
            times = {m: [] for m in models}
            for rnd in range(rounds):
                for model in (models if rnd % 2 == 0 else models[::-1]):   # interleaved, forwards then backwards
                    times[model].append(loop_time(exe, inputs[model], ranks, work))
                print('[peers-cost] %s %d rank(s) round %d: %s' % (code, ranks, rnd + 1, ', '.join('%s %.3f ms' % (m, 1e3 * times[m][-1]) for m in models)),
                      flush=True)
            ratios = {m: sorted(a / b for a, b in zip(times[m], times['none']))[rounds // 2] for m in models}
            result['codes'].setdefault(code, {})[str(ranks)] = dict(ms_per_step={m: 1e3 * sorted(times[m])[rounds // 2] for m in models},
                                                                     ratio_to_none=ratios)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out, 'w') as f:
        json.dump(result, f, indent=1)
    print('[peers-cost] written %s' % out)


if __name__ == '__main__':
    main()
