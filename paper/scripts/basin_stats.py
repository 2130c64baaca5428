"""Small statistics shared by the report scripts (make-report, compare-runs): the exact sign
test, the Wilson score interval and a bootstrap that resamples whole objects, written out so
that no script needs SciPy."""
import random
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


def bootstrap_rates(outcomes, draws=10000, seed=1):
    """The sorted success rates of DRAWS resamples of whole objects: OUTCOMES maps each object
    to its list of 0/1 verdicts (its placements and seeds). Each draw takes as many objects as
    there are, with replacement, and pools their verdicts, so an object's trials stay together
    (they are not independent of each other). Seeded: the same call gives the same rates."""
    objects = sorted(outcomes)
    rng = random.Random(seed)
    sums = [(sum(outcomes[o]), len(outcomes[o])) for o in objects]
    rates = []
    for _ in range(draws):
        k = n = 0
        for _ in objects:
            s, m = sums[rng.randrange(len(sums))]
            k, n = k + s, n + m
        rates.append(k / n if n else 0.0)
    rates.sort()
    return rates


def bootstrap_by_object(outcomes, draws=10000, seed=1, level=0.95):
    """Percentile interval (low, high) of the success rate under bootstrap_rates; (0, 1) for
    no objects."""
    if not outcomes:
        return (0.0, 1.0)
    rates = bootstrap_rates(outcomes, draws, seed)
    return (rates[int((1 - level) / 2 * (draws - 1))], rates[int((1 + level) / 2 * (draws - 1))])
