"""Which code computed a record, and when: the commit and the UTC date every record, run segment and
submission carries, in one place. No YADE import (the login node's plain Python uses it too)."""
import os
import subprocess

from . import files
from .files import utc_now  # noqa: F401  (the date of every record: provenance.utc_now)

HERE = os.path.dirname(os.path.abspath(__file__))


def installed_commit():
    """The commit scripts/run.sh stamped on this package when it installed it (installed.json beside
    it), None when there is no stamp (a checkout's copy)."""
    d = files.read_json(os.path.join(HERE, 'installed.json'), 'install stamp')
    return d.get('commit') if d else None


def commit():
    """The commit of this code: git's, when the package runs from a checkout (its own directory's
    repository, with '-dirty' for uncommitted changes), else the stamp scripts/run.sh installed
    beside it, else 'unknown'."""
    try:
        c = subprocess.run(['git', '-C', HERE, 'rev-parse', '--short', 'HEAD'], capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(['git', '-C', HERE, 'diff', '--quiet', 'HEAD', '--'], capture_output=True).returncode != 0
        return c + ('-dirty' if dirty else '')
    except (OSError, subprocess.CalledProcessError):
        return installed_commit() or 'unknown'


def stamp(command, commit_=None, **more):
    """A record's head: the command that made it, the code's commit (commit_, else this package's) and
    the date, then `more`."""
    return dict(command=command, commit=commit_ or commit(), date=utc_now(), **more)
