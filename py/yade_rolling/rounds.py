"""Statistics of timings taken in alternating rounds (bench/bench_step.py, bench/fused_ab.py): on a
shared machine the speed drifts, so variants are timed in turn within each round and compared by the
ratio within a round; these are the medians and quartiles the records hold."""


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2] if len(xs) % 2 else 0.5 * (xs[len(xs) // 2 - 1] + xs[len(xs) // 2])


def quartiles(xs):
    """The lower and upper quartiles: the elements at a quarter and three quarters of the sorted list."""
    xs = sorted(xs)
    return xs[len(xs) // 4], xs[(3 * len(xs)) // 4]
