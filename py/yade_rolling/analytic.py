"""Closed-form answers of the rolling benchmarks (reference "Benchmarks and their analytic answers").

kappa = m r^2 / I: 2 for a disc, 2.5 for a solid sphere. Everything is SI. No YADE import: usable
from plain Python and from the tests.
"""
import math

G = 9.81
KAPPA = {'2D': 2.0, '3D': 2.5}


def kappa(dim):
    """m r^2/I for a disc ('2D') or a sphere ('3D')."""
    try:
        return KAPPA[dim]
    except KeyError:
        raise ValueError("dim must be '2D' or '3D', got %r" % (dim,))


def slip_phase(v0, mu_s, mu_r, dim, g=G, slope=0.0):
    """End of the initial slip on a plane inclined by `slope` [rad] (rolling up it), omega0 = 0.

    Returns (t1 [s], v1 [m/s]). During slip, friction mu_s g cos(slope) decelerates the centre and
    its torque minus the rolling torque spins the particle up; slip ends when v = r omega.
    """
    k = kappa(dim)
    c = math.cos(slope)
    lin = g * (math.sin(slope) + mu_s * c)           # centre deceleration during slip
    ang = g * c * (mu_s - mu_r) * k                  # r * angular acceleration
    t1 = v0 / (lin + ang)
    return t1, v0 - lin * t1


def rolling_deceleration(mu_r, dim, g=G, slope=0.0):
    """|a| once rolling without slip: g (sin(slope) + mu_r cos(slope)) / (1 + 1/kappa)."""
    k = kappa(dim)
    return g * (math.sin(slope) + mu_r * math.cos(slope)) / (1.0 + 1.0 / k)


def stop_time(v0, mu_r, g=G, slope=0.0):
    """Stop time for any shape with omega0 = 0: v0 / (g (sin(slope) + mu_r cos(slope))).

    Exact because the total impulse of friction + rolling torque about the contact line is
    independent of the slip phase (angular momentum about the contact point).
    """
    return v0 / (g * (math.sin(slope) + mu_r * math.cos(slope)))


def stop_distance(v0, mu_s, mu_r, dim, g=G, slope=0.0):
    """Distance travelled (along the plane) until the stop: slip phase plus rolling phase."""
    t1, v1 = slip_phase(v0, mu_s, mu_r, dim, g, slope)
    lin = g * (math.sin(slope) + mu_s * math.cos(slope))
    a = rolling_deceleration(mu_r, dim, g, slope)
    return v0 * t1 - 0.5 * lin * t1 ** 2 + v1 ** 2 / (2 * a)


def critical_angle(mu_r):
    """Steepest slope [rad] on which rolling resistance holds a particle: tan(beta) = mu_r."""
    return math.atan(mu_r)


def holds_on_slope(mu_r, slope):
    """Whether an ideal type-C contact holds a particle at rest on `slope` [rad]."""
    return math.tan(slope) <= mu_r


def viscous_decay_rate(mu_rv, r, dim, g=G):
    """Type B (objective speed) rolling on a flat wall: the rolling phase decays as
    v(t) = v1 exp(-lambda (t - t1)) [1/s].

    M = -mu_rv r^2 f_n omega with f_n = m g, about the contact point (I + m r^2) omega' = M, so
    lambda = mu_rv r^2 m g / (I + m r^2) = mu_rv g / (1 + 1/kappa).
    """
    return mu_rv * g / (1.0 + 1.0 / kappa(dim))
