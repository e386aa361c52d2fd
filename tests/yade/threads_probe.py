# Small pile run with the current OpenMP thread count; prints the final state (used by test_api).
import os, sys
sys.path.insert(0, sys.argv[1])
from test_api import _two_sphere_pile, O
for model in ('A', 'B', 'C', 'D'):
    _two_sphere_pile(model, n=8)
    O.run(4000, True)
    vals = [c for b in O.bodies for c in tuple(b.state.pos) + tuple(b.state.angVel)]
    print('PROBE ' + ' '.join('%.17g' % v for v in vals))
os._exit(0)
