"""The benchmarks in other codes: one sphere on a flat wall in LIGGGHTS 3.8.0 (Debian's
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
import yade.wrapper as W

from .models import hertz_wall_overlap

# LIGGGHTS model -> (our class, our Ip2 attributes, LIGGGHTS property lines beyond the contact's)
LIGGGHTS_MODELS = {
    'cdt': ('A', {}, []),
    'epsd': ('C', dict(stiffnessRule='aigner3D'), ['coefficientRollingViscousDamping peratomtypepair 1 {eta_r}']),
    'epsd2': ('C', dict(stiffnessRule='shear'), []),
    'epsd3': ('C', dict(stiffnessRule='factor', stiffnessFactor=3.0),
              ['coefficientRollingViscousDamping peratomtypepair 1 {eta_r}', 'rollingStiffness scalar 3.0']),
}


def wall_contact(p, slope_deg):
    """(k_n, k_t, slope [rad], height of the centre [m]) of the sphere resting on the wall in both codes:
    k_n = E r, k_t = (k_s/k_n) k_n, the centre at its equilibrium overlap under the tilted gravity
    (on Hertz-Mindlin, p.family 'hertz': k_n and k_t are not used, the overlap is Hertz's)."""
    kn = p.young * p.radius
    m = p.density * 4.0 / 3.0 * math.pi * p.radius ** 3
    a = math.radians(slope_deg)
    if p.family == 'hertz':
        return kn, p.poisson * kn, a, p.radius - hertz_wall_overlap(p, m * 9.81 * math.cos(a))
    return kn, p.poisson * kn, a, p.radius - m * 9.81 * math.cos(a) / kn


def liggghts_hertz_young(p):
    """Young's modulus [Pa] that gives LIGGGHTS's `model hertz` our Hertz-Mindlin contact against a wall.
    YADE's Ip2_FrictMat_FrictMat_MindlinPhys takes the sphere's radius for both sides of a wall contact
    (R* = r/2), LIGGGHTS the wall as flat (R* = r); both stiffnesses go as E* sqrt(R*), so E / sqrt(2)
    with the same Poisson's ratio makes LIGGGHTS's normal and tangential forces ours."""
    return p.young / math.sqrt(2.0)


def liggghts_exe():
    return shutil.which('liggghts')


def liggghts_input(model, p, slope_deg, t_end, dt, every, out_file, rest=False, omega0=0.0):
    """The LIGGGHTS input of one case: the sphere resting in its equilibrium overlap on the plane z = 0
    under gravity tilted by `slope_deg` towards -x, launched at p.v0 along +x (at rest if `rest`) with the
    spin `omega0` [rad/s] about y."""
    if model not in LIGGGHTS_MODELS:
        raise ValueError('LIGGGHTS rolling model must be one of %s, got %r' % (', '.join(LIGGGHTS_MODELS), model))
    kn, kt, a, z = wall_contact(p, slope_deg)
    if p.family == 'hertz':
        # no normal or tangential dashpot: restitution 1 (our Mindlin's betan = betas = 0)
        props = ['youngsModulus peratomtype %r' % liggghts_hertz_young(p), 'poissonsRatio peratomtype %r' % p.poisson,
                 'coefficientRestitution peratomtypepair 1 1.0']
        contact = 'model hertz tangential history rolling_friction %s' % model
    else:
        props = ['kn peratomtypepair 1 %r' % kn, 'kt peratomtypepair 1 %r' % kt, 'gamman peratomtypepair 1 0', 'gammat peratomtypepair 1 0']
        # no tangential dashpot: gammat = 0 (3.8.0's wall/gran refuses the tangential_damping keyword before `primitive`)
        contact = 'model hooke/stiffness tangential history rolling_friction %s' % model
    props += ['coefficientFriction peratomtypepair 1 %r' % p.mu_s, 'coefficientRollingFriction peratomtypepair 1 %r' % p.mu_r]
    props += [line.format(eta_r=repr(p.eta_r if model != 'epsd2' else 0.0)) for line in LIGGGHTS_MODELS[model][2]]
    lines = ['# yade-rolling peers: %s on %s, slope %g deg (written by py/yade_rolling/peers.py)' % (model, p.family, slope_deg),
             'atom_style granular', 'atom_modify map array sort 0 0.0', 'boundary f f f', 'newton off', 'communicate single vel yes', 'units si',
             # a box far larger than the path (LIGGGHTS drops particles that leave it): one particle, so no bins (nsq) and no sorting
             'region domain block -2 2 -0.5 0.5 -0.5 1 units box', 'create_box 1 domain', 'neighbor %r nsq' % (0.2 * p.radius), 'neigh_modify delay 0']
    # the particle: `set` has no spin in 3.8.0, a data file's Velocities section has (id vx vy vz wx wy wz)
    vx = 0.0 if rest else p.v0
    place = ['create_atoms 1 single 0 0 %r units box' % z, 'set atom 1 diameter %r density %r vx %r' % (2 * p.radius, p.density, vx)]
    if omega0:
        data = out_file + '.data'
        with open(data, 'w') as f:
            f.write('yade-rolling peers particle\n\n1 atoms\n1 atom types\n\n-2 2 xlo xhi\n-0.5 0.5 ylo yhi\n-0.5 1 zlo zhi\n\n'
                    'Atoms\n\n1 1 %r %r 0.0 0.0 %r\n\nVelocities\n\n1 %r 0.0 0.0 0.0 %r 0.0\n' % (2 * p.radius, p.density, z, vx, omega0))
        lines[lines.index('region domain block -2 2 -0.5 0.5 -0.5 1 units box'):lines.index('create_box 1 domain') + 1] = ['read_data %s' % data]
        place = []
    lines += ['fix p%d all property/global %s' % (i, prop) for i, prop in enumerate(props)]
    lines += ['pair_style gran %s' % contact, 'pair_coeff * *', 'timestep %r' % dt,
              'fix gravi all gravity 9.81 vector %r 0.0 %r' % (-math.sin(a), -math.cos(a)),
              'fix floor all wall/gran %s primitive type 1 zplane 0.0' % contact,
              ] + place + ['fix integr all nve/sphere',
              'variable t equal step*dt', 'variable x equal x[1]', 'variable vx equal vx[1]', 'variable wy equal omegay[1]',
              'fix out all print %d "${t} ${x} ${vx} ${wy}" file %s screen no title none' % (every, out_file),
              'thermo 100000', 'run %d' % int(math.ceil(t_end / dt))]
    return '\n'.join(lines) + '\n'


def run_liggghts(model, p, slope_deg, t_end, dt, every, workdir, rest=False, omega0=0.0):
    """Run one case in LIGGGHTS; returns (t, x, v, omega_y) arrays, or raises RuntimeError."""
    exe = liggghts_exe()
    if exe is None:
        raise RuntimeError("liggghts is not installed (scripts/setup_yade.sh installs Debian's liggghts)")
    os.makedirs(workdir, exist_ok=True)
    name = '%s_%s_slope%g%s%s' % (model, p.family, slope_deg, '_rest' if rest else '', '_spin%g' % omega0 if omega0 else '')
    out = os.path.join(workdir, name + '.txt')
    inp = os.path.join(workdir, name + '.in')
    with open(inp, 'w') as f:
        f.write(liggghts_input(model, p, slope_deg, t_end, dt, every, out, rest, omega0))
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


# LAMMPS (Debian's `lammps`, 2022, GRANULAR package): `pair_style granular` and `fix wall/gran granular`
# with `hooke` (k_n, no damping), `tangential linear_history` (k_t, no damping, mu_s) and `rolling sds`,
# our type C: its rolling spring and dashpot act on the rolling displacement R_eff theta, so they take
# k_r / R_eff^2 and C_r / R_eff^2 (R_eff = r against a wall), its cap mu_r R_eff |F_n| is ours.
def epsd_rolling(p):
    """k_r [N m/rad] and C_r [N m s/rad] of our type C (rule aigner3D) for a sphere on a wall: 2.25 k_n mu_r^2 r^2
    and eta_r 2 sqrt(I_r k_r), I_r = 1.4 m r^2, as our Ip2 computes them (and LIGGGHTS's epsd)."""
    kn = p.young * p.radius
    m = p.density * 4.0 / 3.0 * math.pi * p.radius ** 3
    kr = W.Ip2_RollingMat_RollingMat_EpsdPhys.stiffnessRuleFactor('aigner3D') * kn * p.mu_r ** 2 * p.radius ** 2
    return kr, p.eta_r * 2 * math.sqrt(1.4 * m * p.radius ** 2 * kr)


def lammps_exe():
    return shutil.which('lmp')


def lammps_input(p, slope_deg, t_end, dt, every, out_file, rest=False, kr=None, cr=None):
    """The LAMMPS input of one case (as liggghts_input); kr [N m/rad] and cr [N m s/rad] are the rolling
    stiffness and dashpot of our type C for this contact (peers.py takes them from our Ip2's phys)."""
    kn, kt, a, z = wall_contact(p, slope_deg)
    r2 = p.radius ** 2
    contact = 'hooke %r 0.0 tangential linear_history %r 0.0 %r rolling sds %r %r %r' % (kn, kt, p.mu_s, kr / r2, cr / r2, p.mu_r)
    lines = ['# yade-rolling peers: LAMMPS rolling sds, slope %g deg (written by py/yade_rolling/peers.py)' % slope_deg,
             'units si', 'atom_style sphere', 'atom_modify map array sort 0 0.0', 'boundary f f f', 'comm_modify vel yes',
             'region domain block -2 2 -0.5 0.5 -0.5 1 units box', 'create_box 1 domain', 'neighbor %r nsq' % (0.2 * p.radius),
             'neigh_modify delay 0', 'pair_style granular', 'pair_coeff * * %s' % contact, 'timestep %r' % dt,
             'fix gravi all gravity 9.81 vector %r 0.0 %r' % (-math.sin(a), -math.cos(a)),
             'create_atoms 1 single 0 0 %r units box' % z,
             'set atom 1 diameter %r density %r' % (2 * p.radius, p.density),
             'velocity all set %r 0 0 units box' % (0.0 if rest else p.v0),
             'fix integr all nve/sphere',
             'fix floor all wall/gran granular %s zplane 0.0 NULL' % contact,
             # (omega is not an atom vector of LAMMPS's variables: a per-atom compute)
             'compute spin all property/atom omegay',
             'variable t equal time', 'variable x equal x[1]', 'variable vx equal vx[1]', 'variable wy equal c_spin[1]',
             'fix out all print %d "${t} ${x} ${vx} ${wy}" file %s screen no' % (every, out_file),   # (its title line starts with #)
             'thermo 100000', 'run %d' % int(math.ceil(t_end / dt))]
    return '\n'.join(lines) + '\n'


def run_lammps(p, slope_deg, t_end, dt, every, workdir, rest=False, kr=None, cr=None):
    """Run one case in LAMMPS; returns (t, x, v, omega_y) arrays, or raises RuntimeError."""
    exe = lammps_exe()
    if exe is None:
        raise RuntimeError("lmp is not installed (scripts/setup_yade.sh installs Debian's lammps)")
    os.makedirs(workdir, exist_ok=True)
    name = 'lammps_sds_slope%g%s' % (slope_deg, '_rest' if rest else '')
    out, inp = os.path.join(workdir, name + '.txt'), os.path.join(workdir, name + '.in')
    with open(inp, 'w') as f:
        f.write(lammps_input(p, slope_deg, t_end, dt, every, out, rest, kr, cr))
    cmd = ([shutil.which('stdbuf'), '-o0', '-e0'] if shutil.which('stdbuf') else []) + [exe, '-in', inp, '-log', 'none']
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=1800, cwd=workdir)
    if r.returncode != 0 or not os.path.exists(out):
        errors = [line for line in (r.stdout + r.stderr).splitlines() if 'ERROR' in line]
        raise RuntimeError('lmp failed on %s: %s' % (inp, '; '.join(errors) or (r.stdout + r.stderr)[-1500:]))
    data = np.loadtxt(out, ndmin=2)
    return data[:, 0], data[:, 1], data[:, 2], data[:, 3]

