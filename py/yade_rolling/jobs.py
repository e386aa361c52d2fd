"""Names of the job directories of the long runs, in one place: the job scripts (scripts/triaxial.py,
scripts/repose.py) name their directories with them, and the calibration (scripts/calibrate.py) finds
the runs already made by them. No YADE import: plain Python reads it too."""


def triaxial(model, mu_r, spheres, strain, seed, family='linear'):
    # (the linear family's names carry no family: those of the runs made before Hertz was offered)
    return '%s-%smu%g-n%d-e%g-seed%d' % (model, '' if family == 'linear' else family + '-', mu_r, spheres, strain, seed)


def repose(model, family, mu_r, spheres, seed):
    return '%s-%s-mu%g-n%d-seed%d' % (model, family, mu_r, spheres, seed)
