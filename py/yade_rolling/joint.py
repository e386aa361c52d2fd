"""Calibrating several contact parameters against several measurements at once (mu_s and mu_r against an
angle of repose and a critical-state friction angle, say), each measurement with its uncertainty and
the model's own seed scatter carried into the answer. No YADE import: the search is given
`observe(runs)`, which returns each run's observables (yade-batch or SLURM jobs that reuse every run
already made, or a synthetic model in the tests).

The method, and why not GrainLearning's sequential Monte Carlo: with two or three parameters and a
budget of about 25 runs, a Gaussian-process surrogate of each observable over the parameter box, fitted
to every run made, carries more of each run's information than SMC's resampled particles (GrainLearning's
YADE tutorials spend 40 runs on two parameters). So:
- an initial quasi-random design (scrambled Sobol points, fixed seed: the search is deterministic, so a
  search killed and started again asks for the same runs and finds them made), some of its points run
  with a second seed, whose differences give the seed scatter (pooled over the points, each observable);
- per observable a GP (constant times an anisotropic squared-exponential kernel; the seed scatter as its
  noise, so that a single run is not taken for the material's mean);
- the posterior of the parameters on a grid over the box (uniform prior): for each target
  N(target; GP mean, target sigma^2 + GP variance), multiplied; its 68 % and 95 % highest-density regions
  are the credible regions;
- the next runs where the posterior is and the surrogate is unsure (posterior density times the GP
  variance relative to the target's), a batch at a time (a run's predicted value stands in for it while
  the rest of the batch is chosen), until the surrogate's uncertainty where the posterior is (its
  posterior-weighted RMS) is below half of every target's width and the most probable point meets every target, or the budget is spent;
- "unreachable" when no point of the box comes within 3 combined standard deviations (the target's
  and the surrogate's) of every target: then the nearest reachable point and the target it misses.
"""
import math
import warnings
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Target:
    name: str          # the observable ('repose', 'phi_cs', ...)
    value: float       # the laboratory value [deg, or the observable's unit]
    sigma: float       # its standard uncertainty (same unit)


@dataclass
class Param:
    name: str
    lo: float
    hi: float


def _triples(text, option, form, make, valid, why):
    """The comma-separated NAME:X:Y items of a command-line option, each made by make(name, x, y) and
    checked by valid(item); ValueError naming the option and the item."""
    out = []
    for item in text.split(','):
        parts = item.split(':')
        try:
            assert len(parts) == 3
            made = make(parts[0], float(parts[1]), float(parts[2]))
        except (ValueError, AssertionError):
            raise ValueError('%s: %r is not %s (numbers)' % (option, item, form)) from None
        if not valid(made):
            raise ValueError('%s: %s needs %s, not %r' % (option, parts[0], why, item))
        out.append(made)
    if len({x.name for x in out}) != len(out):
        raise ValueError('%s: a name is given twice in %r' % (option, text))
    return out


def parse_targets(text):
    """'repose:32:0.5,phi_cs:30:0.5' -> [Target]; ValueError naming what is wrong."""
    return _triples(text, '--targets', 'NAME:VALUE:SIGMA', Target, lambda t: math.isfinite(t.value) and t.sigma > 0 and math.isfinite(t.sigma),
                    'a finite value and a finite sigma > 0')


def parse_params(text):
    """'mu_s:0.3:0.9,mu_r:0:0.5' -> [Param]; ValueError naming what is wrong."""
    return _triples(text, '--params', 'NAME:LOW:HIGH', Param, lambda p: math.isfinite(p.lo) and math.isfinite(p.hi) and p.hi > p.lo,
                    'LOW < HIGH, both finite')


@dataclass
class Run:
    point: dict        # {parameter: value}
    seed: int
    values: dict       # {observable: value}


@dataclass
class Result:
    status: str                        # 'calibrated', 'unreachable', 'not-converged'
    best: dict = None                  # the most probable point {parameter: value}
    predicted: dict = None             # the surrogate at `best`: {observable: (mean, sd)}
    region68: dict = None              # {parameter: (low, high)} of the 68 % highest-density region
    region95: dict = None
    region95_cells: list = None        # the grid points of the 95 % region (for the report's figure)
    posterior_mean: dict = None
    posterior_sd: dict = None
    scatter: dict = None               # the seed scatter found, {observable: standard deviation}
    missed: str = None                 # unreachable: the target the nearest reachable point misses most
    runs: list = field(default_factory=list)
    message: str = ''


def sobol_points(params, n, seed=0):
    """n scrambled Sobol points in the box (n a power of two keeps the sequence balanced)."""
    from scipy.stats import qmc
    u = qmc.Sobol(d=len(params), scramble=True, seed=seed).random(n)
    return [to_point(params, x) for x in u]


def to_point(params, u):
    return {p.name: p.lo + float(x) * (p.hi - p.lo) for p, x in zip(params, u)}


def to_unit(params, point):
    return np.array([(point[p.name] - p.lo) / (p.hi - p.lo) for p in params])


def pooled_scatter(runs, names, floor):
    """{observable: pooled standard deviation over seeds} of the points run with more than one seed
    (None for an observable no point was repeated for); at least `floor` (a scatter of 0 from a few
    repeats would make the surrogate interpolate one seed's value exactly)."""
    groups = {}
    for r in runs:
        groups.setdefault(tuple(sorted(r.point.items())), []).append(r)
    out = {}
    for k in names:
        ss, dof = 0.0, 0
        for g in groups.values():
            v = [r.values[k] for r in g if k in r.values]
            if len(v) > 1:
                m = sum(v) / len(v)
                ss += sum((x - m) ** 2 for x in v)
                dof += len(v) - 1
        out[k] = max(math.sqrt(ss / dof), floor[k]) if dof else None
    return out


class Surrogate:
    """One GP per observable over the unit box, the seed scatter as its noise."""

    def __init__(self, params, runs, names, scatter):
        from sklearn.exceptions import ConvergenceWarning
        from sklearn.gaussian_process import GaussianProcessRegressor
        from sklearn.gaussian_process.kernels import RBF, ConstantKernel
        self.params, self.names = params, names
        X = np.array([to_unit(params, r.point) for r in runs])
        self.models = {}
        for k in names:
            y = np.array([r.values[k] for r in runs])
            mean, scale = float(y.mean()), float(y.std()) or 1.0
            kernel = ConstantKernel(1.0, (1e-3, 1e3)) * RBF(length_scale=[0.5] * len(params), length_scale_bounds=(0.05, 20.0))
            gp = GaussianProcessRegressor(kernel=kernel, alpha=(scatter[k] / scale) ** 2, normalize_y=False, optimizer='fmin_l_bfgs_b',
                                          n_restarts_optimizer=0, random_state=0)
            with warnings.catch_warnings():
                # (a length scale at its bound is an observable flat along a parameter: an answer, not a fault)
                warnings.simplefilter('ignore', ConvergenceWarning)
                gp.fit(X, (y - mean) / scale)
            self.models[k] = (gp, mean, scale)

    def predict(self, U):
        """{observable: (means, standard deviations)} of the material's response (the seeds' mean) at unit points U."""
        out = {}
        for k, (gp, mean, scale) in self.models.items():
            m, s = gp.predict(U, return_std=True)
            out[k] = (mean + scale * m, scale * s)
        return out

    def believe(self, u, values):
        """The same GPs (kernels kept) with `values` at unit point u added as if measured: for choosing
        the rest of a batch without the runs."""
        for k, (gp, mean, scale) in self.models.items():
            X = np.vstack([gp.X_train_, u])
            y = np.append(gp.y_train_, (values[k] - mean) / scale)
            gp2 = type(gp)(kernel=gp.kernel_, alpha=gp.alpha, optimizer=None, normalize_y=False)
            gp2.fit(X, y)
            self.models[k] = (gp2, mean, scale)


def grid(params, per_axis=81, n_random=4096):
    """The points the posterior is evaluated on, in the unit box: a full grid for up to two
    parameters, Sobol points beyond."""
    d = len(params)
    if d <= 2:
        axes = np.meshgrid(*[np.linspace(0, 1, per_axis)] * d, indexing='ij')
        return np.stack([a.ravel() for a in axes], axis=1)
    from scipy.stats import qmc
    return qmc.Sobol(d=d, scramble=True, seed=1).random(n_random)


def posterior(pred, targets):
    """Normalised posterior weights on the grid and the combined z-scores {observable: z}."""
    logp = 0.0
    z = {}
    for t in targets:
        m, s = pred[t.name]
        var = t.sigma ** 2 + s ** 2
        z[t.name] = (m - t.value) / np.sqrt(var)
        logp = logp - 0.5 * z[t.name] ** 2 - 0.5 * np.log(var)
    w = np.exp(logp - np.max(logp))
    return w / w.sum(), z


def hpd(w, mass):
    """Indices of the highest-density grid points holding `mass` of the posterior."""
    order = np.argsort(-w)
    k = int(np.searchsorted(np.cumsum(w[order]), mass)) + 1
    return order[:k]


def calibrate_jointly(observe, targets, params, seeds=(1,), repeat_seed=2, initial=8, repeated=3, batch=2, max_runs=25,
                      scatter_floor=None, sd_fraction=0.5, progress=None):
    """The parameter set(s) meeting every target (see the module's docstring).

    observe(runs) -> the same runs' observables: given [(point, seed)], returns [{observable: value}];
    runs already made are found by the caller's runner (the search asks for the same runs again when it
    is started again). `seeds`: the seeds of every point; `repeated` of the initial points are also run
    with `repeat_seed` for the seed scatter. Stops at `max_runs` runs (one run: one point and seed, every
    observable measured)."""
    names = [t.name for t in targets]
    floor = scatter_floor or {t.name: 0.05 * t.sigma for t in targets}
    say = progress or (lambda msg: None)
    runs = []

    def run(pairs):
        pairs = pairs[:max(0, max_runs - len(runs))]
        if not pairs:
            return
        for (p, s), values in zip(pairs, observe(pairs)):
            missing = [k for k in names if k not in values or not math.isfinite(values[k])]
            if missing:
                raise ValueError('the run at %s seed %d gave no %s' % (p, s, ', '.join(missing)))
            runs.append(Run(dict(p), s, {k: float(values[k]) for k in names}))

    design = sobol_points(params, initial)
    run([(p, s) for p in design for s in seeds] + [(p, repeat_seed) for p in design[:repeated]])
    U = grid(params)
    while True:
        scatter = pooled_scatter(runs, names, floor)
        scatter = {k: (v if v is not None else floor[k]) for k, v in scatter.items()}
        gp = Surrogate(params, runs, names, scatter)
        pred = gp.predict(U)
        w, z = posterior(pred, targets)
        i95, i68 = hpd(w, 0.95), hpd(w, 0.68)
        best = int(np.argmax(w))
        # the surrogate's uncertainty where the posterior is (its weighted RMS), relative to each
        # target's width: small, and more runs would not move the answer
        unsure = max(math.sqrt(float(np.sum(w * pred[t.name][1] ** 2))) / t.sigma for t in targets)
        zbest = {k: float(z[k][best]) for k in names}
        meets = all(abs(v) <= 2 for v in zbest.values())
        worst = np.max(np.abs(np.stack([z[k] for k in names])), axis=0)
        nearest = int(np.argmin(worst))
        say('[joint] %d runs: best %s, z %s, surrogate sd / sigma where the posterior is %.2f'
            % (len(runs), {k: round(v, 4) for k, v in to_point(params, U[best]).items()}, {k: round(v, 2) for k, v in zbest.items()}, unsure))
        status = None
        if meets and unsure <= sd_fraction:
            status = 'calibrated'
        elif worst[nearest] > 3 and len(runs) > initial * len(seeds) + repeated:
            # (the surrogate's own uncertainty is in z: even where it knows little, no point of the box
            # comes within 3 combined standard deviations of every target; once a batch has looked)
            status = 'unreachable'
        elif len(runs) >= max_runs:
            status = 'not-converged'
        if status:
            break
        # the next batch: where the posterior is and the surrogate is unsure; each chosen point's
        # predicted values stand in for its run while the rest of the batch is chosen
        chosen = []
        for _ in range(min(batch, max_runs - len(runs))):
            p2 = gp.predict(U)
            w2, _ = posterior(p2, targets)
            score = w2 * sum(p2[t.name][1] ** 2 / t.sigma ** 2 for t in targets)
            for c in chosen:
                score[np.linalg.norm(U - c, axis=1) < 1e-9] = -1
            for r in runs:
                score[np.linalg.norm(U - to_unit(params, r.point), axis=1) < 1e-9] = -1
            j = int(np.argmax(score))
            chosen.append(U[j])
            gp.believe(U[j:j + 1], {k: float(p2[k][0][j]) for k in names})
        run([(to_point(params, u), s) for u in chosen for s in seeds])

    pts = np.array([[p.lo + u[i] * (p.hi - p.lo) for i, p in enumerate(params)] for u in U])
    mean = {p.name: float(np.sum(w * pts[:, i])) for i, p in enumerate(params)}
    sd = {p.name: float(math.sqrt(max(0.0, np.sum(w * (pts[:, i] - mean[p.name]) ** 2)))) for i, p in enumerate(params)}

    def box(idx):
        return {p.name: (float(pts[idx, i].min()), float(pts[idx, i].max())) for i, p in enumerate(params)}

    at = nearest if status == 'unreachable' else best
    res = Result(status=status, best=to_point(params, U[at]), predicted={k: (float(pred[k][0][at]), float(pred[k][1][at])) for k in names},
                 region68=box(i68), region95=box(i95), region95_cells=[to_point(params, U[i]) for i in i95],
                 posterior_mean=mean, posterior_sd=sd, scatter=scatter, runs=runs)
    if status == 'unreachable':
        res.missed = max(names, key=lambda k: abs(float(z[k][nearest])))
        m, s = res.predicted[res.missed]
        t = next(t for t in targets if t.name == res.missed)
        res.message = ('no point of the box meets every target: the nearest, %s, gives %s %.3g +- %.2g against %.3g +- %.2g'
                       % ({k: round(v, 4) for k, v in res.best.items()}, t.name, m, s, t.value, t.sigma))
        res.region68 = res.region95 = None
        res.region95_cells = None
    elif status == 'not-converged':
        res.message = '%d runs made, the budget: the surrogate sd where the posterior is, %.2f of the targets\' sigma' % (len(runs), unsure)
    return res


def reach(params, runs, names, scatter, per_axis=41):
    """What the surrogate says the class reaches over the box: {observable: (lowest, highest) mean},
    and the predicted pairs of the first two observables on a grid (for the reachable map). From runs
    spread over the box (a design, the records): a calibration's runs gather near its answer, and the
    surrogate extrapolates far from them."""
    gp = Surrogate(params, runs, names, scatter)
    U = grid(params, per_axis)
    pred = gp.predict(U)
    extent = {k: (float(pred[k][0].min()), float(pred[k][0].max())) for k in names}
    pairs = list(zip(*(map(float, pred[k][0]) for k in names[:2])))
    return extent, pairs
