# yade-rolling's laws in YADE's own checks (`yade --check`; installed beside YADE's by this module's
# CMake): Case 1 of Ai et al. (2011), a sphere launched on a flat wall, against its analytic stop time
# and distance for types A and C (0.5 %: the linear family's error is ~1e-4, a wrong term of the answer
# ~10 %) and type B's exponential decay (2 %: the slip phase's tail in the fit), on both contact
# families (C on Hertz-Mindlin within 1 % at E = 1e7 Pa, where its spring's elastic rotation before the
# cap shortens the stop by 0.5 %).
from yade_rolling import scenarios
from yade_rolling.models import Params

for family, model, tol in (('linear', 'A', 0.005), ('linear', 'C', 0.005), ('hertz', 'A', 0.005), ('hertz', 'C', 0.01)):
    r = scenarios.rolling_on_wall(model, Params(dim='3D', family=family), slope_deg=0, t_after=0.15)
    for key in ('t_stop', 'distance'):
        err = r.error(key)
        if err is None or not abs(err) < tol:
            raise YadeCheckError('yade-rolling case 1, %s on %s: %s measured %r against %r analytic (tolerance %g)'  # noqa: F821 (checkList.py's)
                                 % (model, family, key, r.measured.get(key), r.analytic.get(key), tol))
for family in ('linear', 'hertz'):
    r = scenarios.rolling_on_wall('B', Params(dim='3D', family=family, mu_rv=2.0), slope_deg=0, t_after=0.0)
    rate, expected = r.measured['decay_rate'], r.analytic['decay_rate']
    if r.measured['t_stop'] is not None or not abs(rate - expected) < 0.02 * expected:
        raise YadeCheckError('yade-rolling case 1, B on %s: stop %r, decay rate %r against %r' % (family, r.measured['t_stop'], rate, expected))  # noqa: F821
O.reset()
