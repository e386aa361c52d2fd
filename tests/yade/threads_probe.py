# Small scenes run with the current OpenMP thread count; prints the final states (used by test_api).
import os, sys
sys.path.insert(0, sys.argv[1])
from test_api import _two_sphere_pile, _pyramid, O
for scene in (lambda m: _two_sphere_pile(m, n=8), _pyramid):
    for model in ('A', 'B', 'C', 'D'):
        scene(model)
        O.run(4000, True)
        vals = [c for b in O.bodies for c in tuple(b.state.pos) + tuple(b.state.angVel)]
        print('PROBE ' + ' '.join('%.17g' % v for v in vals), flush=True)
os._exit(0)
