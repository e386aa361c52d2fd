"""The command line of the scenario scripts (scripts/case0.py, case1.py, case2.py): the classes to run,
2D or 3D, and each case's own number, parsed once here."""
import argparse

from .models import ROLLING_MODELS


def case_options(description, argv, **numbers):
    """The options of a case script: `models` (the classes named, all four when none), `dim` ('2D'
    with --2d, else '3D') and one float option per keyword of `numbers` (its default), e.g. mu_r=0.2."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument('models', nargs='*', metavar='CLASS', help='rolling classes to run, of %s (default: all)' % ', '.join(ROLLING_MODELS))
    ap.add_argument('--2d', dest='two_d', action='store_true', help='discs in a plane instead of spheres')
    for name, default in numbers.items():
        ap.add_argument('--' + name, type=float, default=default, help='(default %g)' % default)
    a = ap.parse_args(argv)
    bad = [m for m in a.models if m not in ROLLING_MODELS]
    if bad:
        ap.error('unknown class %s; choose from %s' % (', '.join(bad), ', '.join(ROLLING_MODELS)))
    a.models = a.models or list(ROLLING_MODELS)
    a.dim = '2D' if a.two_d else '3D'
    return a
