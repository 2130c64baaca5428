"""basin_stats's bootstrap over whole objects against closed forms on toy tables."""
import os
import sys

sys.path.insert(0, sys.argv[1])
from basin_stats import bootstrap_by_object, bootstrap_rates  # noqa: E402

# Every object the same: no spread, the interval is the rate itself.
same = {f"o{i}": [1, 1, 0, 1] for i in range(6)}
assert bootstrap_by_object(same) == (0.75, 0.75), bootstrap_by_object(same)

# Two objects of four trials each, one always passing and one always failing: a resample
# pools 0, 1 or 2 copies of the passing one (rates 0, 1/2, 1 with probabilities 1/4, 1/2,
# 1/4). Whole objects stay together: no other rate appears, as resampling single trials would.
two = {"a": [1, 1, 1, 1], "b": [0, 0, 0, 0]}
rates = bootstrap_rates(two, draws=20000, seed=3)
assert set(rates) <= {0.0, 0.5, 1.0}, set(rates)
share = {v: rates.count(v) / len(rates) for v in (0.0, 0.5, 1.0)}
for v, p in ((0.0, 0.25), (0.5, 0.5), (1.0, 0.25)):
    assert abs(share[v] - p) < 0.02, share
assert bootstrap_by_object(two, draws=20000, seed=3) == (0.0, 1.0)

# Equal trials per object: the pooled rate of a resample is the mean of n object rates drawn
# with replacement, of mean p and variance s2 / n, s2 the objects' rates' variance (1/n form).
table = {"a": [1, 1, 1, 0], "b": [1, 0, 0, 0], "c": [1, 1, 1, 1], "d": [0, 0, 1, 0], "e": [1, 1, 0, 1]}
p_i = [sum(v) / len(v) for v in table.values()]
n = len(p_i)
mean = sum(p_i) / n
s2 = sum((p - mean) ** 2 for p in p_i) / n
rates = bootstrap_rates(table, draws=40000, seed=5)
m = sum(rates) / len(rates)
var = sum((r - m) ** 2 for r in rates) / len(rates)
assert abs(m - mean) < 0.005, (m, mean)
assert abs(var - s2 / n) < 0.05 * s2 / n, (var, s2 / n)

# Seeded: the same call, the same interval; another seed, (almost surely) other draws.
assert bootstrap_rates(table, 500, 7) == bootstrap_rates(table, 500, 7)
assert bootstrap_rates(table, 500, 7) != bootstrap_rates(table, 500, 8)
assert bootstrap_by_object({}) == (0.0, 1.0)
print("ok")
