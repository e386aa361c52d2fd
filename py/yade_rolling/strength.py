"""Strength and dilatancy of a triaxial test from its sampled rows (scripts/triaxial.py), without
YADE: scripts/gather.py triaxial recomputes them from the full rows with the code of its commit."""
import math


def summary(rows):
    """Peak and critical-state friction angles [deg] (critical: the mean over the last fifth of the
    axial strain), the largest dilatancy angle [deg] (sin psi = -de_v / (2 de_1 - de_v), compression
    positive, over steps of at least 1 % axial strain; steps where the sample contracts laterally,
    2 de_1 - de_v <= 0, as in a collapse, are outside the formula and skipped), the final
    coordination number, the fraction of contacts at full rolling mobilisation over the last fifth."""
    good = [r for r in rows if r['sin_phi'] is not None]
    if len(good) < 5:
        return {}
    end = good[-1]['axial']
    last = [r['sin_phi'] for r in good if r['axial'] >= 0.8 * end]
    peak = max(r['sin_phi'] for r in good)
    psi = None
    j = 0
    for i in range(len(good)):
        while j < i and good[i]['axial'] - good[j + 1]['axial'] >= 0.01:
            j += 1
        d1, dv = good[i]['axial'] - good[j]['axial'], good[i]['volumetric'] - good[j]['volumetric']
        if d1 >= 0.01 and 2 * d1 - dv > 0:
            s = -dv / (2 * d1 - dv)
            psi = s if psi is None else max(psi, s)
    deg = lambda s: math.degrees(math.asin(max(-1.0, min(1.0, s))))   # noqa: E731
    mob = [r['mobilised'] for r in good if r['axial'] >= 0.8 * end and r['mobilised'] is not None]
    return dict(phi_peak_deg=deg(peak), phi_cs_deg=deg(sum(last) / len(last)), psi_max_deg=None if psi is None else deg(psi),
                coordination_final=good[-1]['coordination'], mobilised_final=(sum(mob) / len(mob)) if mob else None,
                volumetric_final=good[-1]['volumetric'])
