# Copy the finished full-size sandpile jobs (scripts/sandpile_full.py) into records/sandpile_full/, one
# record per job; a record already there that differs is kept, with a warning (yade_rolling.gather.sandpile_full).
#   python3 scripts/gather_sandpile_full.py RUNS_DIR records/sandpile_full
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling import gather  # noqa: E402

for p in gather.sandpile_full(sys.argv[1], sys.argv[2]):
    print('wrote %s' % p)
