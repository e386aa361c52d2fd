"""Calibrating mu_r to a measured observable (an angle of repose, a triaxial friction angle): the
inverse problem users solve, per class, with its uncertainty.

The search knows nothing of YADE: it is given `observe(mu_r, seeds)`, which returns the observable of
each seed's run at that mu_r (running what is not in the records yet: yade-batch on this machine, the
SLURM runner of yade_rolling.cluster on a cluster, or a synthetic curve in the tests), and
- brackets the target between two measured mu_r (the ends first: mu_lo and mu_hi), so that a class
  whose curve stays below the target over the whole range is called unreachable, with the highest
  value measured, instead of being extrapolated;
- narrows the bracket by regula falsi on the seed means (Illinois' halving of the side that stays, so
  that a curve that bends does not stall the search), until the mean at a point is within the combined
  uncertainty of the target: sqrt(target_sigma^2 + sem^2), sem the seed scatter's standard error;
- reports mu_r (the point that met the target, moved by its residual over the local slope) with an
  interval: the target's and the scatter's uncertainty carried through that slope (the secant to the
  other bracketing point), every point it used, and whether it converged within `max_points`.
"""
import functools
import math
import statistics
from dataclasses import dataclass, field


@dataclass
class Point:
    mu_r: float
    values: list                   # the observable of each seed's run [deg, or the observable's unit]

    @property
    def mean(self):
        return statistics.fmean(self.values)

    @property
    def sem(self):
        """Standard error of the mean over the seeds (0 for a single seed: its scatter is not known,
        and the caller's `scatter` stands in for it)."""
        return statistics.stdev(self.values) / math.sqrt(len(self.values)) if len(self.values) > 1 else 0.0


@dataclass
class Result:
    status: str                    # 'calibrated', 'unreachable-above', 'unreachable-below', 'not-converged'
    mu_r: float = None             # the calibrated value (None if unreachable)
    interval: tuple = None         # (low, high) of mu_r
    target: float = None
    target_sigma: float = None
    highest: float = None          # the highest mean measured (unreachable-above: what the class gives at most)
    lowest: float = None
    points: list = field(default_factory=list)  # every Point used, in the order measured
    message: str = ''
    at_end: bool = False           # met only within the uncertainty at the end of the range measured: no crossing measured

    def as_dict(self):
        return dict(status=self.status, mu_r=self.mu_r, interval=self.interval, target=self.target, target_sigma=self.target_sigma,
                    highest=self.highest, lowest=self.lowest, message=self.message,
                    points=[dict(mu_r=p.mu_r, values=list(p.values), mean=p.mean, sem=p.sem) for p in self.points])


def calibrate(observe, target, target_sigma, seeds=(1, 2), mu_lo=0.0, mu_hi=0.5, max_points=8, scatter=0.0, resolution=1e-4):
    """mu_r in [mu_lo, mu_hi] whose observable matches `target` within its uncertainty.

    observe(mu_r, seeds) -> list of values, one per seed (it may return fewer, e.g. records only);
    target, target_sigma: the laboratory's value and its standard uncertainty (same unit);
    scatter: the observable's seed-to-seed standard deviation where a point has a single seed
    (measured elsewhere), so that the tolerance is never tighter than the simulation can resolve;
    max_points: batch points (mu_r values) at most, the two ends included;
    resolution: new points are put on this grid of mu_r (a job name and a table line per point).
    The observable is assumed to rise with mu_r (as the angles do); a curve that falls is refused."""
    for name, v in (('target', target), ('target_sigma', target_sigma), ('mu_lo', mu_lo), ('mu_hi', mu_hi), ('scatter', scatter)):
        if not (isinstance(v, (int, float)) and math.isfinite(v)):
            raise ValueError('%s must be a finite number, got %r' % (name, v))
    if not (target_sigma > 0):
        raise ValueError('target_sigma must be > 0 (the laboratory uncertainty), got %r' % target_sigma)
    if not (0 <= mu_lo < mu_hi):
        raise ValueError('need 0 <= mu_lo < mu_hi, got %r, %r' % (mu_lo, mu_hi))
    if not (isinstance(max_points, int) and max_points >= 2):
        raise ValueError('max_points must be an integer >= 2, got %r' % (max_points,))
    points = []

    def measure(mu):
        vals = list(observe(mu, tuple(seeds)))
        if not vals or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in vals):
            raise ValueError('observe(%g) gave no finite value: %r' % (mu, vals))
        p = Point(mu, vals)
        points.append(p)
        return p

    tolerance = functools.partial(_tolerance, target_sigma=target_sigma, scatter=scatter)
    result = functools.partial(_result, points, target, target_sigma)   # (points grows as the search measures)

    # the two ends in one batch where the observer can (observe.prefetch: one yade-batch table, one array job)
    if hasattr(observe, 'prefetch'):
        observe.prefetch([mu_lo, mu_hi], tuple(seeds))
    lo, hi = measure(mu_lo), measure(mu_hi)
    for p in (lo, hi):
        if abs(p.mean - target) <= tolerance(p):
            return result('calibrated', *_estimate(p, lo if p is hi else hi, target, tolerance(p), mu_lo, mu_hi),
                          'met at mu_r = %g, the end of the range' % p.mu_r, at_end=True)
    if hi.mean < lo.mean - tolerance(lo):
        raise ValueError('the observable falls with mu_r (%.4g at %g, %.4g at %g): the search assumes it rises' % (lo.mean, lo.mu_r, hi.mean, hi.mu_r))
    if target > hi.mean:
        return result('unreachable-above', message='the class gives at most %.4g at mu_r = %g (target %.4g +- %.4g)' % (hi.mean, hi.mu_r, target, target_sigma))
    if target < lo.mean:
        return result('unreachable-below', message='the class gives at least %.4g at mu_r = %g (target %.4g +- %.4g)' % (lo.mean, lo.mu_r, target, target_sigma))
    side = 0   # Illinois: which end stayed last time (-1 low, +1 high)
    wlo, whi = lo.mean - target, hi.mean - target   # weighted residuals
    while len(points) < max_points:
        mu = (lo.mu_r * whi - hi.mu_r * wlo) / (whi - wlo)
        # never on an end (a flat stretch of the curve would put it there): within the middle 90 %
        mu = min(max(mu, lo.mu_r + 0.05 * (hi.mu_r - lo.mu_r)), hi.mu_r - 0.05 * (hi.mu_r - lo.mu_r))
        mu = round(mu / resolution) * resolution
        if mu <= lo.mu_r or mu >= hi.mu_r:
            break   # the bracket is narrower than the grid
        p = measure(mu)
        if abs(p.mean - target) <= tolerance(p):
            other = hi if p.mean < target else lo
            return result('calibrated', *_estimate(p, other, target, tolerance(p), mu_lo, mu_hi),
                          'met at mu_r = %g (%.4g against %.4g +- %.4g)' % (p.mu_r, p.mean, target, tolerance(p)))
        if p.mean < target:
            lo, wlo = p, p.mean - target
            if side == -1:
                whi /= 2
            side = -1
        else:
            hi, whi = p, p.mean - target
            if side == +1:
                wlo /= 2
            side = +1
    # not within the tolerance after max_points: the bracket's interpolation, with the bracket as interval
    mu = (lo.mu_r * (hi.mean - target) - hi.mu_r * (lo.mean - target)) / (hi.mean - lo.mean)
    return result('not-converged', mu, (lo.mu_r, hi.mu_r), 'bracketed in [%g, %g] after %d points' % (lo.mu_r, hi.mu_r, len(points)))


def _result(points, target, target_sigma, status, mu=None, interval=None, message='', at_end=False):
    """The Result of a search or an interpolation over the points it used."""
    means = [p.mean for p in points]
    return Result(status, mu, interval, target, target_sigma, max(means), min(means), points, message, at_end)


def _tolerance(p, target_sigma, scatter):
    """How close a point's mean must come to the target: the target's uncertainty and the point's seed
    sem combined (one seed: `scatter` stands for its sem)."""
    sem = p.sem if len(p.values) > 1 else scatter / math.sqrt(len(p.values))
    return math.sqrt(target_sigma ** 2 + sem ** 2)


def _estimate(p, other, target, tol, mu_lo, mu_hi):
    """mu_r and its interval from the point p that met the target: p's mu_r moved by the residual over
    the secant slope to the other bracketing point, +- the tolerance carried through that slope (a
    slope of zero or of the wrong sign: p's mu_r, and the whole range)."""
    slope = (other.mean - p.mean) / (other.mu_r - p.mu_r) if other.mu_r != p.mu_r else 0.0
    if not slope > 0:
        return p.mu_r, (mu_lo, mu_hi)
    half = tol / slope
    mu = min(max(p.mu_r + (target - p.mean) / slope, mu_lo), mu_hi)
    return mu, (max(mu_lo, mu - half), min(mu_hi, mu + half))


# At mu_r = 0 this project's classes apply no rolling torque in the triaxial and repose specs (A's, C's
# and D's caps and B's viscous coefficient are zero; C's k_r, of the default rule, and with it its
# dashpot, are zero too): the contact law of 'none', the same trajectory bit for bit (the records show
# it, tests/python/test_calibrate.py holds them to it), so a run of any of them at mu_r = 0 serves all
# (YADE's CohesionMoment anchor, 'cohfrict', is another law).
SAME_AT_ZERO = ('A', 'B', 'C', 'D', 'none')


def same_law(model, mu):
    """The classes whose runs at mu_r = mu are the same as model's."""
    return SAME_AT_ZERO if (mu == 0 and model in SAME_AT_ZERO) else (model,)


def measured_mus(runs, model):
    """The mu_r at which the runs hold model's observable (another class's run at mu_r = 0 counts)."""
    return sorted({r['spec']['mu_r'] for r in runs if r['model'] in same_law(model, r['spec']['mu_r'])})


def records_store(runs, model, observable='phi_cs_deg'):
    """store(mu_r, seeds) -> {seed: value} over a list of finished runs (records/triaxial.json's
    'runs'): what a search may reuse without running anything."""
    def store(mu, seeds):
        models = same_law(model, mu)
        return {r['spec'].get('seed', 1): r[observable] for r in runs
                if r['model'] in models and abs(r['spec']['mu_r'] - mu) < 1e-12 and r['spec'].get('seed', 1) in seeds}
    return store


def cached(observe, store):
    """observe() that takes what `store` has (runs already made are reused, never repeated) and
    calls `observe` only for the seeds it lacks."""
    def both(mu, seeds):
        have = store(mu, seeds)
        missing = tuple(s for s in seeds if s not in have)
        new = dict(zip(missing, observe(mu, missing))) if missing else {}
        return [have[s] if s in have else new[s] for s in seeds if s in have or s in new]
    return both


def interpolate(points, target, target_sigma, scatter=0.0):
    """The calibration the measured points alone give, running nothing: mu_r where the piecewise
    linear curve through the points' means crosses the target, with the interval of calibrate();
    beyond the measured range, as calibrate() decides at its ends: 'interpolated' at an end whose mean
    meets the target within the combined uncertainty (the estimate of calibrate(), said in the message),
    else 'unreachable-above' / '-below'. points: [Point], any order."""
    pts = sorted(points, key=lambda p: p.mu_r)
    if len(pts) < 2:
        raise ValueError('interpolate needs two measured points at least')
    means = [p.mean for p in pts]
    res = functools.partial(_result, pts, target, target_sigma)
    if not min(means) <= target <= max(means):
        end = pts[means.index(max(means))] if target > max(means) else pts[means.index(min(means))]
        tol = _tolerance(end, target_sigma, scatter)
        if abs(end.mean - target) <= tol:
            i = pts.index(end)
            other = pts[i - 1] if i > 0 else pts[1]   # the secant to its measured neighbour
            mu, interval = _estimate(end, other, target, tol, pts[0].mu_r, pts[-1].mu_r)
            return res('interpolated', mu, interval, 'met within the uncertainty at the measured end mu_r = %g (%.4g against %.4g +- %.4g)'
                       % (end.mu_r, end.mean, target, tol), at_end=True)
    if target > max(means):
        return res('unreachable-above', message='the class gives at most %.4g (at mu_r = %g); target %.4g +- %.4g'
                   % (max(means), pts[means.index(max(means))].mu_r, target, target_sigma))
    if target < min(means):
        return res('unreachable-below', message='the class gives at least %.4g; target %.4g' % (min(means), target))
    for a, b in zip(pts, pts[1:]):
        if (a.mean - target) * (b.mean - target) <= 0 and a.mean != b.mean:
            mu = a.mu_r + (target - a.mean) * (b.mu_r - a.mu_r) / (b.mean - a.mean)
            sem = max(a.sem, b.sem) or scatter
            tol = math.sqrt(target_sigma ** 2 + sem ** 2)
            slope = (b.mean - a.mean) / (b.mu_r - a.mu_r)
            if slope > 0:
                interval = (max(pts[0].mu_r, mu - tol / slope), min(pts[-1].mu_r, mu + tol / slope))
            else:
                interval = (pts[0].mu_r, pts[-1].mu_r)
            return res('interpolated', mu, interval, 'between the measured mu_r = %g and %g' % (a.mu_r, b.mu_r))
    return res('not-converged', message='no crossing between measured points')


def table_stem(observable, model, family, spheres, strain, seeds, mus):
    """The name of a search's batch table (and of its SLURM submission directory): everything a job's
    name holds, so that two searches over one runs directory never share a table."""
    from yade_rolling import jobs
    return 'calibrate-%s-%s-%s-n%d%s-seeds%s-mu%s' % (observable, model, family, spheres, '' if strain is None else '-e' + jobs.number(strain),
                                                      '_'.join(str(s) for s in sorted(set(seeds))), '_'.join(jobs.number(mu) for mu in sorted(mus)))
