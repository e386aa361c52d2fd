# A yade-batch table on a SLURM cluster: submit it as a requeueable array job, follow it, gather its
# record (yade_rolling.cluster; docs/setup.md, "On a cluster").
#   python3 scripts/cluster.py submit scripts/triaxial.table scripts/triaxial.py --runs=/shared/runs/triaxial [--cpus=2 --time=12:00:00]
#   python3 scripts/cluster.py status /shared/runs/triaxial
#   python3 scripts/cluster.py gather /shared/runs/triaxial
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from yade_rolling.cluster import main  # noqa: E402

# (the records of this checkout: where `gather` writes without --record)
sys.exit(main(sys.argv[1:], records_dir=os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'records')))
