"""Small statistics shared by the report scripts (make-report, compare-runs): the exact sign
test and the Wilson score interval, written out so that no script needs SciPy."""
from math import comb, sqrt


def sign_test_p(gained, lost):
    """Two-sided exact sign test of gained against lost (ties dropped)."""
    n, k = gained + lost, min(gained, lost)
    if n == 0:
        return 1.0
    return min(1.0, 2.0 * sum(comb(n, i) for i in range(k + 1)) / 2.0 ** n)


def wilson(successes, trials, z=1.959963984540054):
    """95 % Wilson score interval (low, high) of successes/trials; (0, 1) for no trials.
    The same formula as eval::wilson in src/basin/eval/statistics.cpp."""
    if trials <= 0:
        return (0.0, 1.0)
    p = successes / trials
    d = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / d
    half = z * sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / d
    return (max(0.0, centre - half), min(1.0, centre + half))
