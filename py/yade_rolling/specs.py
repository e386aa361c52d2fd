"""The specs of the checkpointed tests (the triaxial cell, the lifted-cylinder repose test): every
parameter a run's result depends on, in one dataclass per test, stored whole in each checkpoint and
record, and compared whole before a run is resumed or reused (yade_rolling.jobs.mismatch). No YADE
import: the calibration and the gathers read them with plain Python."""
import math
from dataclasses import dataclass

# fields that choose how a run is computed, not what it computes (a run made either way is the same
# measurement: the fused loop follows InteractionLoop's trajectory, tests/yade/test_fused.py); left out
# when a stored run is compared with the one asked for
HOW_NOT_WHAT = frozenset(('fused', 'arrays'))


@dataclass
class TriaxialSpec:
    n_spheres: int = 2000
    radius: float = 1e-3          # mean radius [m]
    fuzz: float = 0.3             # radii uniform in radius (1 +- fuzz) [-]
    young: float = 1e8            # [Pa], k_n = E r
    poisson: float = 0.3          # k_s/k_n [-]
    density: float = 2650.0       # [kg/m^3]
    mu_s: float = 0.5             # sliding friction coefficient [-]
    mu_r: float = 0.1             # rolling friction coefficient [-]
    eta_r: float = 0.3            # rolling damping ratio (type C) [-]
    confining: float = 1e5        # confining stress [Pa]
    strain_rate: float = 1.0      # axial strain rate [1/s]
    axial_strain: float = 0.3     # final axial strain [-]
    damping: float = 0.2          # NewtonIntegrator local damping [-]
    safety: float = 0.3           # dt as a fraction of utils.PWaveTimeStep() [-]
    sample_strain: float = 0.002  # axial strain between samples [-]
    seed: int = 1
    fused: bool = True            # contacts in FusedInteractionLoop (the same trajectory, cheaper); False: YADE's InteractionLoop
    family: str = 'linear'        # contact law of A-D and 'none': 'linear' (k_n = E r) or 'hertz' (Hertz-Mindlin, poisson its ratio)

    def inertial_number(self):
        return self.strain_rate * 2 * self.radius * math.sqrt(self.density / self.confining)


@dataclass
class ReposeSpec:
    """One repose test. Lengths [m], speeds [m/s], times [s]."""
    n_spheres: int = 2000            # poured spheres
    radius: float = 0.0025           # their mean radius [m]
    polydispersity: float = 0.1      # radii uniform within +-this fraction of the mean [-]
    cylinder_radius: float = None    # inner radius of the lifted cylinder [m]; None: 35 mm for 2000 spheres, scaled with n^(1/3)
    base_radius: float = None        # radius of the rough base (fixed spheres of the mean radius) [m]; None: 120 mm for 2000, scaled so
    mu_r: float = 0.2                # rolling friction coefficient [-]
    mu_s: float = 0.7                # sliding friction coefficient [-]
    eta_r: float = 0.3               # rolling damping ratio (type C) [-]
    young: float = 5e6               # [Pa] (Hertz: Young's modulus; linear: k_n = E r)
    poisson: float = 0.3             # [-]
    density: float = 2500.0          # [kg/m^3]
    normal_damping: float = 0.3      # normal dashpot, fraction of critical (RollingMat.normalDamping; Hertz: Mindlin's betan) [-]
    lift_speed: float = 0.1          # [m/s]
    settle_time: float = 0.25        # of the filled column before the lift [s]
    rest_time: float = 1.0           # at most, after the lift [s]
    rest_energy: float = 1e-4        # kinetic / potential energy at which the heap is at rest [-]
    safety: float = 0.2              # time step: this fraction of the P-wave step [-]
    family: str = 'linear'           # 'linear' or 'hertz'
    seed: int = 1

    def __post_init__(self):
        # one shape at every size: the column's height over its width and the heap's foot on the base
        # stay the same as n changes (a cone's volume goes as its radius cubed)
        scale = (self.n_spheres / 2000.0) ** (1.0 / 3.0)
        if self.cylinder_radius is None:
            self.cylinder_radius = 0.035 * scale
        if self.base_radius is None:
            self.base_radius = 0.12 * scale
