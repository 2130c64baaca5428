"""compare-runs on synthetic reproduce.csv files: the paired counts and the sign test's p
against a brute-force enumeration, the Wilson interval against its closed form at a known
point, and the refusals (other trials, other poses, malformed values, missing files), each a
one-line error naming the file, exit 2, and no JSON left behind."""
import itertools
import json
import os
import subprocess
import sys
import tempfile

script = sys.argv[1]
HEAD = ("object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,cloud_points,grasps,grasp_type,example,"
        "likelihood,success_lift,success_strict,displacement_m,rotation_deg,reason,infer_s,trial_s\n")


def run_csv(root, name, trials):
    """trials: [(object, placement, azimuth, type, lift, strict)]."""
    path = os.path.join(root, name + ".csv")
    with open(path, "w") as f:
        f.write(HEAD)
        for o, p, az, t, lift, strict in trials:
            f.write(f"{o},{p},{az},0.01,-0.02,0.25,1000,10,{t},0,100.5,{lift},{strict},0.01,2,,10,20\n")
    return path


def call(*args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)


def brute_sign_p(gained, lost):
    """Two-sided sign test by enumerating every outcome of n fair coins."""
    n = gained + lost
    k = min(gained, lost)
    tail = sum(1 for bits in itertools.product((0, 1), repeat=n) if sum(bits) <= k)
    return min(1.0, 2 * tail / 2 ** n)


with tempfile.TemporaryDirectory() as root:
    objects = [f"obj{i}" for i in range(6)]
    base_trials, cand_trials = [], []
    # 12 trials: baseline lifts 4; the candidate gains 5 and loses 1 (11 paired outcomes).
    outcomes = [(0, 1), (0, 1), (0, 1), (0, 1), (0, 1), (1, 0), (1, 1), (1, 1), (1, 1), (0, 0), (0, 0), (0, 0)]
    for i, (b, c) in enumerate(outcomes):
        o, p = objects[i // 2], i % 2
        base_trials.append((o, p, 30 * i, "rim", b, b))
        cand_trials.append((o, p, 30 * i, "handle" if i < 3 else "rim", c, 0))
    base = run_csv(root, "base", base_trials)
    cand = run_csv(root, "cand", cand_trials)
    out = os.path.join(root, "cmp.json")
    r = call(base, cand, "--json", out)
    assert r.returncode == 0, r.stderr
    assert "+5/-1 of 12" in r.stdout, r.stdout
    res = json.load(open(out))
    c = res["candidates"][0]
    assert len(c["gained"]) == 5 and len(c["lost"]) == 1, c
    assert abs(c["sign_test_p"] - brute_sign_p(5, 1)) < 1e-12, (c["sign_test_p"], brute_sign_p(5, 1))
    assert abs(c["sign_test_p"] - 0.21875) < 1e-12  # 2 · (1 + 6) / 64
    assert c["lift"]["successes"] == 8 and c["strict"]["successes"] == 0
    assert res["baseline"]["lift"]["successes"] == 4
    assert "judged_lift" not in c and "judged_strict_paired" not in c  # runs without the judge
    # the randomised judge's columns: its rates, and strict paired trial by trial (an empty
    # cell, no plan, is a failure)
    def judged_csv(name, verdicts):
        path = os.path.join(root, name + ".csv")
        with open(path, "w") as f:
            f.write(HEAD.rstrip("\n") + ",judged_lift,judged_strict\n")
            for i, (jl, js) in enumerate(verdicts):
                o, p = objects[i // 2], i % 2
                f.write(f"{o},{p},{30 * i},0.01,-0.02,0.25,1000,10,rim,0,100.5,1,1,0.01,2,,10,20,{jl},{js}\n")
        return path
    jb = judged_csv("jbase", [(1, 1), (1, 0), ("", ""), (0, 0)] + [(0, 0)] * 8)
    jc = judged_csv("jcand", [(1, 0), (1, 1), (1, 1), (1, 1)] + [(0, 0)] * 8)
    r = call(jb, jc, "--json", out)
    assert r.returncode == 0, r.stderr
    j = json.load(open(out))["candidates"][0]
    assert j["judged_lift"]["successes"] == 4 and j["judged_strict"]["successes"] == 3, j
    assert j["judged_strict_paired"] == {"gained": 3, "lost": 1, "sign_test_p": brute_sign_p(3, 1)}, j
    assert "paired under the randomised judge (strict): +3/-1" in r.stdout, r.stdout
    assert "randomised judge: lift 2/12, strict 1/12" in r.stdout, r.stdout
    assert c["types"] == {"handle": {"chosen": 3, "lifted": 3}, "rim": {"chosen": 9, "lifted": 5}}, c["types"]
    assert c["type_changed"] == 3
    # Wilson at 8/12 (closed form evaluated independently): centre and half-width.
    z = 1.959963984540054
    n, p = 12, 8 / 12
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * ((p * (1 - p) / n + z * z / (4 * n * n)) ** 0.5) / (1 + z * z / n)
    lo, hi = c["lift"]["wilson95"]
    assert abs(lo - (centre - half)) < 1e-12 and abs(hi - (centre + half)) < 1e-12
    assert 0.390 < lo < 0.391 and 0.861 < hi < 0.862, (lo, hi)  # 8/12: [39.1 %, 86.2 %]
    # A run against itself: nothing gained or lost, p = 1. A folder works as the argument.
    os.makedirs(os.path.join(root, "same"))
    os.replace(run_csv(root, "copy", base_trials), os.path.join(root, "same", "reproduce.csv"))
    r = call(base, os.path.join(root, "same"))
    assert r.returncode == 0 and "+0/-0 of 12" in r.stdout and "p = 1.000" in r.stdout, r.stdout + r.stderr

    def refused(args, *needles):
        bad_json = os.path.join(root, "bad.json")
        r = call(*args, "--json", bad_json)
        assert r.returncode == 2, (args, r.returncode, r.stdout, r.stderr)
        line = r.stderr.strip()
        assert "\n" not in line, line
        for n in needles:
            assert n in line, (n, line)
        assert not os.path.exists(bad_json), "a JSON file was left behind"

    # Other trials: one trial missing.
    refused([base, run_csv(root, "short", cand_trials[:-1])], "short.csv", "obj5 placement 1", "same trials")
    # Other poses: the same names at another azimuth (another --seed).
    moved = [(o, p, az + 1, t, l, s) for o, p, az, t, l, s in cand_trials]
    refused([base, run_csv(root, "moved", moved)], "moved.csv", "another pose", "--seed")
    # Malformed values and files.
    refused([base, run_csv(root, "nan", [(o, p, "nan", t, l, s) for o, p, az, t, l, s in cand_trials])],
            "nan.csv:2", "azimuth_deg", "'nan'")
    refused([base, run_csv(root, "two", [(o, p, az, t, 2 if i == 3 else l, s)
                                         for i, (o, p, az, t, l, s) in enumerate(cand_trials)])],
            "two.csv:5", "success_lift", "'2'")
    refused([base, run_csv(root, "dup", cand_trials + cand_trials[:1])], "dup.csv", "appears twice")
    empty = os.path.join(root, "empty.csv")
    open(empty, "w").close()
    refused([base, empty], "empty.csv", "no trials")
    other = os.path.join(root, "other.csv")
    with open(other, "w") as f:
        f.write("a,b\n1,2\n")
    refused([base, other], "other.csv", "no column 'object'")
    refused([base, os.path.join(root, "missing.csv")], "missing.csv", "cannot read")
    binary = os.path.join(root, "binary.csv")
    with open(binary, "wb") as f:
        f.write(b"\xff\xfe\x00object\n")
    refused([base, binary], "binary.csv")

    # The held diagnostic (reproduce.csv in newer runs): counted when every run has it,
    # validated like the verdicts, and absent from older runs' output.
    def held_csv(name, helds):
        path = os.path.join(root, name + ".csv")
        with open(path, "w") as f:
            f.write(HEAD.rstrip("\n") + ",held,seat_displacement_m,seat_rotation_deg\n")
            for (o, p, az, t, lift, strict), h in zip(base_trials, helds):
                f.write(f"{o},{p},{az},0.01,-0.02,0.25,1000,10,{t},0,100.5,{lift},{strict},0.01,2,,10,20,{h},0.01,3\n")
        return path
    helds = [1 if i % 3 else 0 for i in range(len(base_trials))]
    r = call(held_csv("held_a", helds), held_csv("held_b", helds), "--json", os.path.join(root, "held.json"))
    assert r.returncode == 0, r.stderr
    want = f"held (diagnostic) {sum(helds)}/{len(helds)}; "
    assert r.stdout.count(want) == 2, (want, r.stdout)
    js = json.load(open(os.path.join(root, "held.json")))
    assert js["baseline"]["held"]["successes"] == sum(helds) and js["candidates"][0]["held"]["trials"] == len(helds)
    r = call(base, held_csv("held_c", helds))  # one run without the column: no held count for it
    assert r.returncode == 0 and r.stdout.count("held (diagnostic)") == 1, r.stdout
    refused([base, held_csv("held_bad", [2] + helds[1:])], "held_bad.csv:2", "held", "'2'")

    # --pairs: each (baseline, candidate) pair compared on its own trials (another seed: other
    # poses), then pooled — gained and lost summed, the sign test on the sums (brute force).
    # Pair 1 is (base, cand) above: +5/-1. Pair 2, at other poses: +1/-3 of 12.
    base2 = [(o, p, az + 7, t, l, s) for o, p, az, t, l, s in base_trials]
    flip = {0: 1, 6: 0, 7: 0, 8: 0}  # trial 0 gained (0 -> 1); 6, 7, 8 lost (1 -> 0)
    cand2 = [(o, p, az, t, flip.get(i, l), s) for i, (o, p, az, t, l, s) in enumerate(base2)]
    b2, c2 = run_csv(root, "base2", base2), run_csv(root, "cand2", cand2)
    out = os.path.join(root, "pairs.json")
    r = call("--pairs", base, cand, b2, c2, "--json", out)
    assert r.returncode == 0, r.stderr
    assert "+5/-1 of 12" in r.stdout and "+1/-3 of 12" in r.stdout, r.stdout
    q = json.load(open(out))["pooled"]
    assert (q["pairs"], q["trials"], q["gained"], q["lost"]) == (2, 24, 6, 4), q
    assert abs(q["sign_test_p"] - brute_sign_p(6, 4)) < 1e-12, q
    assert q["lift"] == {"baseline": 4 + 4, "candidate": 8 + 2} and q["strict"] == {"baseline": 8, "candidate": 4}, q
    assert "held" not in q  # no run has the column
    assert f"pooled over 2 pairs: +6/-4 of 24 (two-sided sign test p = {brute_sign_p(6, 4):.3f}); lift 8 -> 10" in r.stdout, r.stdout
    # A pair whose runs hold other poses is refused like a plain comparison; so is an odd count.
    refused(["--pairs", base, cand, base, c2], "cand2.csv", "another pose")
    refused(["--pairs", base, cand, b2], "--pairs needs an even number of runs, got 3")
    refused([base], "need a baseline and a candidate, got 1")

    # Agreement over several runs of the same trials (e.g. replays under error draws): counted
    # against a brute-force tally of the outcomes above (base, cand) and a third run.
    third = [(o, p, az, t, 1 if i % 3 == 0 else 0, s) for i, (o, p, az, t, l, s) in enumerate(base_trials)]
    c3 = run_csv(root, "third", third)
    out = os.path.join(root, "agree.json")
    r = call(base, cand, c3, "--json", out)
    assert r.returncode == 0, r.stderr
    lifts = [b + c + (1 if i % 3 == 0 else 0) for i, (b, c) in enumerate(outcomes)]
    want = {"runs": 3, "trials": 12, "lifted_in_every_run": lifts.count(3), "lifted_in_none": lifts.count(0),
            "lifted_in_some": sum(1 for n in lifts if 0 < n < 3), "mean_lifts_per_run": sum(lifts) / 3}
    g = json.load(open(out))["agreement"]
    assert g == want, (g, want)
    assert (f"agreement over the 3 runs: of 12 trials {want['lifted_in_every_run']} lifted in every run, "
            f"{want['lifted_in_none']} in none, {want['lifted_in_some']} in some") in r.stdout, r.stdout
    r = call(base, cand)  # one candidate: nothing to agree on beyond the pairing
    assert r.returncode == 0 and "agreement" not in r.stdout, r.stdout
print("compare-runs: ok")
