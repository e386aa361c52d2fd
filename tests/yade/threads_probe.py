# Small scenes run with the current OpenMP thread count; prints the final states (used by test_api).
#   threads_probe.py TESTDIR [PACKED_PREFIX]: PACKED_PREFIX<model>.yade.gz are poured boxes saved by the test
import os, sys
sys.path.insert(0, sys.argv[1])
from test_api import _two_sphere_pile, _pyramid, O

for scene, steps in ((lambda m: _two_sphere_pile(m, n=8), 4000), (_pyramid, 4000), (lambda m: _pyramid(m, 'hertz'), 4000)):
    for model in ('A', 'B', 'C', 'D'):
        scene(model)
        O.run(steps, True)
        vals = [c for b in O.bodies for c in tuple(b.state.pos) + tuple(b.state.angVel)]
        print('PROBE ' + ' '.join('%.17g' % v for v in vals), flush=True)
if len(sys.argv) > 2:
    # hundreds of contacts, several per body, split between the threads: from the same saved state
    for model in ('A', 'B', 'C', 'D'):
        O.load(sys.argv[2] + model + '.yade.gz')
        O.run(300, True)
        vals = [c for b in O.bodies for c in tuple(b.state.pos) + tuple(b.state.angVel)]
        print('PROBE ' + ' '.join('%.17g' % v for v in vals), flush=True)
        print('CONTACTS %s %d' % (model, O.interactions.countReal()), flush=True)
    # the same from the same saved states under FusedInteractionLoop
    from yade_rolling.models import fuse_loops
    for model in ('A', 'B', 'C', 'D'):
        O.load(sys.argv[2] + model + '.yade.gz')
        fuse_loops()
        O.run(300, True)
        vals = [c for b in O.bodies for c in tuple(b.state.pos) + tuple(b.state.angVel)]
        print('PROBE ' + ' '.join('%.17g' % v for v in vals), flush=True)
    # and type C's with its contact arrays
    O.load(sys.argv[2] + 'C.yade.gz')
    loop = fuse_loops(arrays=True)[0]
    O.run(300, True)
    vals = [c for b in O.bodies for c in tuple(b.state.pos) + tuple(b.state.angVel)]
    print('PROBE ' + ' '.join('%.17g' % v for v in vals), flush=True)
    print('ARRAYS %d' % loop.arrayContacts, flush=True)
os._exit(0)
