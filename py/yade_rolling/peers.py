"""The benchmarks in other codes (issue 16): one sphere on a flat wall in LIGGGHTS 3.8.0 (Debian's
`liggghts`) with its rolling models, beside our classes and the analytic answers.

The same law in both codes: a linear normal spring k_n = E r and tangential spring k_t = (k_s/k_n) k_n
(LIGGGHTS `model hooke/stiffness`, our RollingMat with young = E, poisson = k_s/k_n), no normal or
tangential damping (gamman = gammat = 0, so LIGGGHTS's tangential dashpot, which would act uncapped on
the first step of a contact, is zero), Coulomb friction mu_s, and the rolling models
mapped one to one (LIGGGHTS source, rolling_model_*.h): `cdt` is our type A (cap mu_r R_r |F_n|);
`epsd` is our type C with the 'aigner3D' rule (k_r = 2.25 k_n mu_r^2 R_r^2, C_r = eta_r 2 sqrt(I_r k_r)
with I_r = 1.4 m r^2 against a wall, no dashpot at full mobilisation: plasticDamping f = 0); `epsd2` is
C with the 'shear' rule (k_r = k_t R_r^2) and no dashpot; `epsd3` is C with the 'factor' rule (its
factor read from `property/global rollingStiffness` in 3.8.0, whatever its documentation says).
LIGGGHTS's box is made large: it silently drops particles that leave it.

The input files are written here and run with `liggghts -in`; the particle is sampled every `every`
steps by `fix print`, and the stop, distance and residual motion are measured by the same code as
ours (scenarios._stop_and_residual).
"""
import math
import os
import shutil
import subprocess

import numpy as np

# LIGGGHTS model -> (our class, our Ip2 attributes, LIGGGHTS property lines beyond the contact's)
LIGGGHTS_MODELS = {
    'cdt': ('A', {}, []),
    'epsd': ('C', dict(stiffnessRule='aigner3D'), ['coefficientRollingViscousDamping peratomtypepair 1 {eta_r}']),
    'epsd2': ('C', dict(stiffnessRule='shear'), []),
    'epsd3': ('C', dict(stiffnessRule='factor', stiffnessFactor=3.0),
              ['coefficientRollingViscousDamping peratomtypepair 1 {eta_r}', 'rollingStiffness scalar 3.0']),
}


def liggghts_exe():
    return shutil.which('liggghts')


def liggghts_input(model, p, slope_deg, t_end, dt, every, out_file, rest=False):
    """The LIGGGHTS input of one case: the sphere resting in its equilibrium overlap on the plane z = 0
    under gravity tilted by `slope_deg` towards -x, launched at p.v0 along +x (at rest if `rest`)."""
    if model not in LIGGGHTS_MODELS:
        raise ValueError('LIGGGHTS rolling model must be one of %s, got %r' % (', '.join(LIGGGHTS_MODELS), model))
    kn = p.young * p.radius
    kt = p.poisson * kn
    m = p.density * 4.0 / 3.0 * math.pi * p.radius ** 3
    a = math.radians(slope_deg)
    z = p.radius - m * 9.81 * math.cos(a) / kn
    props = ['kn peratomtypepair 1 %r' % kn, 'kt peratomtypepair 1 %r' % kt, 'gamman peratomtypepair 1 0', 'gammat peratomtypepair 1 0',
             'coefficientFriction peratomtypepair 1 %r' % p.mu_s, 'coefficientRollingFriction peratomtypepair 1 %r' % p.mu_r]
    props += [line.format(eta_r=repr(p.eta_r if model != 'epsd2' else 0.0)) for line in LIGGGHTS_MODELS[model][2]]
    # no tangential dashpot: gammat = 0 (3.8.0's wall/gran refuses the tangential_damping keyword before `primitive`)
    contact = 'model hooke/stiffness tangential history rolling_friction %s' % model
    lines = ['# yade-rolling peers: %s, slope %g deg (written by py/yade_rolling/peers.py)' % (model, slope_deg),
             'atom_style granular', 'atom_modify map array sort 0 0.0', 'boundary f f f', 'newton off', 'communicate single vel yes', 'units si',
             # a box far larger than the path (LIGGGHTS drops particles that leave it): one particle, so no bins (nsq) and no sorting
             'region domain block -2 2 -0.5 0.5 -0.5 1 units box', 'create_box 1 domain', 'neighbor %r nsq' % (0.2 * p.radius), 'neigh_modify delay 0']
    lines += ['fix p%d all property/global %s' % (i, prop) for i, prop in enumerate(props)]
    lines += ['pair_style gran %s' % contact, 'pair_coeff * *', 'timestep %r' % dt,
              'fix gravi all gravity 9.81 vector %r 0.0 %r' % (-math.sin(a), -math.cos(a)),
              'fix floor all wall/gran %s primitive type 1 zplane 0.0' % contact,
              'create_atoms 1 single 0 0 %r units box' % z,
              'set atom 1 diameter %r density %r vx %r' % (2 * p.radius, p.density, 0.0 if rest else p.v0),
              'fix integr all nve/sphere',
              'variable t equal step*dt', 'variable x equal x[1]', 'variable vx equal vx[1]', 'variable wy equal omegay[1]',
              'fix out all print %d "${t} ${x} ${vx} ${wy}" file %s screen no title none' % (every, out_file),
              'thermo 100000', 'run %d' % int(math.ceil(t_end / dt))]
    return '\n'.join(lines) + '\n'


def run_liggghts(model, p, slope_deg, t_end, dt, every, workdir, rest=False):
    """Run one case in LIGGGHTS; returns (t, x, v, omega_y) arrays, or raises RuntimeError."""
    exe = liggghts_exe()
    if exe is None:
        raise RuntimeError('liggghts is not installed (bash scripts/run.sh peers installs it)')
    os.makedirs(workdir, exist_ok=True)
    name = '%s_slope%g%s' % (model, slope_deg, '_rest' if rest else '')
    out = os.path.join(workdir, name + '.txt')
    inp = os.path.join(workdir, name + '.in')
    with open(inp, 'w') as f:
        f.write(liggghts_input(model, p, slope_deg, t_end, dt, every, out, rest))
    # unbuffered: on an input error LIGGGHTS calls MPI_Abort, which would lose its buffered message
    cmd = ([shutil.which('stdbuf'), '-o0', '-e0'] if shutil.which('stdbuf') else []) + [exe, '-in', inp, '-log', 'none']
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=1800, cwd=workdir)
    with open(os.path.join(workdir, name + '.log'), 'w') as f:
        f.write(r.stdout + r.stderr)
    if r.returncode != 0 or not os.path.exists(out):
        errors = [line for line in (r.stdout + r.stderr).splitlines() if 'ERROR' in line]
        raise RuntimeError('liggghts failed on %s: %s' % (inp, '; '.join(errors) or (r.stdout + r.stderr)[-1500:]))
    data = np.loadtxt(out, ndmin=2)
    return data[:, 0], data[:, 1], data[:, 2], data[:, 3]
