"""audit-rules on synthetic audit.csv files: each rule's choice worked out by hand for a few
trials whose candidates make the rules disagree, the pooled counts and the sign test's p
against a brute-force enumeration, the proxy's agreement and within-trial AUC counted by
hand, and the refusals (missing columns, bad flags, ranks out of order, NaN, unknown
baseline, missing file), each a one-line error naming the file, exit 2, no JSON left."""
import itertools
import json
import os
import subprocess
import sys
import tempfile

script = sys.argv[1]
HEAD = ("object,placement,rank,executed,grasp_type,example,likelihood,proxy_made,proxy_lift,proxy_held,"
        "proxy_displacement_m,proxy_rotation_deg,object_lift,object_held,object_displacement_m,object_rotation_deg\n")


def write(root, name, rows):
    """rows: [(object, placement, rank, executed, proxy_lift, proxy_held, disp, rot, object_lift)]."""
    path = os.path.join(root, name)
    with open(path, "w") as f:
        f.write(HEAD)
        for o, p, r, ex, pl, ph, d, rot, ol in rows:
            f.write(f"{o},{p},{r},{ex},rim,0,100.5,1,{pl},{ph},{d},{rot},{ol},{ol},0.01,2\n")
    return path


def call(*args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)


def brute_sign_p(gained, lost):
    n, k = gained + lost, min(gained, lost)
    tail = sum(1 for bits in itertools.product((0, 1), repeat=n) if sum(bits) <= k)
    return min(1.0, 2 * tail / 2 ** n)


failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


with tempfile.TemporaryDirectory() as root:
    # Trial A: ranks 0..2; proxy lifts 1 (margin 0.8: 4 cm) and 2 (margin 0.2: 3 deg);
    #   held: only 2. Object lifts only 2. first-lift -> 1 (fails), margin -> 2 (lifts),
    #   first-held -> 2 (lifts), rank1 -> 0 (fails).
    # Trial B: proxy lifts 0 (margin 0.5 by rotation: 7.5 deg) and 1 (margin 0.1); object lifts 0 only.
    #   first-lift -> 0 (lifts), margin -> 1 (fails), first-held (none held) -> 0 (lifts).
    # Trial C: no proxy lift; object lifts 1 only: every rule -> 0 (fails); oracle lifts.
    # Trial D (second file): proxy lifts 0 and 2 with equal margins 0.3: margin -> 0 (tie to
    #   the better rank); object lifts 0 and 2. Every rule lifts.
    a = [("A", 0, 0, 0, 0, 0, "", "", 0), ("A", 0, 1, 1, 1, 0, 0.04, 1.0, 0), ("A", 0, 2, 0, 1, 1, 0.001, 3.0, 1)]
    b = [("B", 1, 0, 1, 1, 0, 0.001, 7.5, 1), ("B", 1, 1, 0, 1, 0, 0.005, 0.3, 0)]
    c = [("C", 0, 0, 1, 0, 0, 0.2, 40, 0), ("C", 0, 1, 0, 0, 0, 0.3, 2, 1)]
    d = [("D", 0, 0, 1, 1, 0, 0.015, 1, 1), ("D", 0, 1, 0, 0, 0, 0.2, 1, 0), ("D", 0, 2, 0, 1, 0, 0.001, 4.5, 1)]
    f1 = write(root, "one.csv", a + b + c)
    os.mkdir(os.path.join(root, "run2"))
    write(os.path.join(root, "run2"), "audit.csv", d)
    out = os.path.join(root, "rules.json")
    r = call(f1, os.path.join(root, "run2"), "--json", out)
    check(r.returncode == 0, f"pooled run exits 0: {r.returncode} {r.stderr}")
    s = json.load(open(out))
    rules = s["rules"]
    check(s["trials"] == 4 and s["candidates"] == 10, f"counts {s['trials']} {s['candidates']}")
    check(rules["rank1"]["lift"] == 2, f"rank1 {rules['rank1']['lift']}")        # B, D
    check(rules["first-lift"]["lift"] == 2, f"first-lift {rules['first-lift']['lift']}")  # B, D
    check(rules["margin"]["lift"] == 2, f"margin {rules['margin']['lift']}")      # A, D
    check(rules["first-held"]["lift"] == 3, f"first-held {rules['first-held']['lift']}")  # A, B, D
    check(rules["margin"]["gained"] == 1 and rules["margin"]["lost"] == 1, f"margin vs first-lift {rules['margin']}")
    check(rules["margin"]["gained_trials"] == [[0, "A", 0]] and rules["margin"]["lost_trials"] == [[0, "B", 1]],
          f"margin trials {rules['margin']['gained_trials']} {rules['margin']['lost_trials']}")
    check(abs(rules["margin"]["sign_test_p"] - brute_sign_p(1, 1)) < 1e-12, "margin p")
    check(rules["first-held"]["gained"] == 1 and rules["first-held"]["lost"] == 0, "first-held vs first-lift")
    check(abs(rules["first-held"]["sign_test_p"] - brute_sign_p(1, 0)) < 1e-12, "first-held p")
    check(rules["margin"]["other_choice"] == 2, f"margin other choice {rules['margin']['other_choice']}")  # A, B
    check(s["oracle"]["lift"] == 4, f"oracle {s['oracle']}")
    # agreement: A 1/3 (ranks 0 and 2 agree... rank0 0/0 agree, rank1 1/0 no, rank2 1/1 yes) = 2,
    # B: 1/1 yes, 1/0 no = 1; C: 0/0 yes, 0/1 no = 1; D: 1/1, 0/0, 1/1 = 3 -> 7 of 10.
    check(abs(s["proxy"]["agreement"] - 0.7) < 1e-12, f"agreement {s['proxy']['agreement']}")
    # AUC pairs (lifter, failer): A (2,0) win, (2,1) tie; B (0,1) tie; C (1,0) tie;
    # D (0,1) win, (2,1) win -> 3 wins + 3 halves over 6 pairs = 0.75.
    check(s["proxy"]["auc_pairs"] == 6 and abs(s["proxy"]["auc_within_trial"] - 0.75) < 1e-12,
          f"auc {s['proxy']}")
    check(s["executed_is_first_lift"] is True, "executed equals first-lift")
    check("margin" in r.stdout and "oracle" in r.stdout, "printed table")
    r = call(f1, "--baseline", "rank1")
    check(r.returncode == 0 and "(baseline)" in r.stdout, "another baseline")

    # a --verify-per-type audit: ranks rise but skip (0, 3, 7); the rules pick by position
    p = write(root, "skip.csv", [("S", 0, 0, 0, 0, 0, "", "", 0), ("S", 0, 3, 1, 1, 0, 0.03, 1, 1),
                                 ("S", 0, 7, 0, 1, 0, 0.001, 1, 0)])
    r = call(p, "--json", os.path.join(root, "skip.json"))
    check(r.returncode == 0, f"skipping ranks accepted: {r.stderr}")
    k = json.load(open(os.path.join(root, "skip.json")))["rules"]
    check(k["first-lift"]["lift"] == 1 and k["margin"]["lift"] == 0 and k["rank1"]["lift"] == 0,
          f"skipping ranks: {k['first-lift']['lift']} {k['margin']['lift']} {k['rank1']['lift']}")

    # refusals
    def refused(path_or_args, needle, what):
        args = path_or_args if isinstance(path_or_args, list) else [path_or_args]
        bad_json = os.path.join(root, "bad.json")
        r = call(*args, "--json", bad_json)
        check(r.returncode == 2, f"{what}: exit {r.returncode}")
        check(needle in r.stderr and r.stderr.count("\n") == 1, f"{what}: message {r.stderr!r}")
        check(not os.path.exists(bad_json), f"{what}: JSON written")

    p = os.path.join(root, "nocol.csv")
    open(p, "w").write("object,placement,rank\nA,0,0\n")
    refused(p, "no column 'executed'", "missing column")
    p = write(root, "flag.csv", [("A", 0, 0, 2, 0, 0, "", "", 0)])
    refused(p, "executed must be 0 or 1, got '2'", "bad flag")
    p = write(root, "order.csv", [("A", 0, 1, 0, 0, 0, "", "", 0)])
    refused(p, "rank 1 where rank 0 was expected", "ranks out of order")
    p = write(root, "down.csv", [("A", 0, 0, 0, 0, 0, "", "", 0), ("A", 0, 3, 0, 0, 0, "", "", 0),
                                 ("A", 0, 2, 0, 0, 0, "", "", 0)])
    refused(p, "rank 2 where a rank above 3 was expected", "ranks going down")
    p = write(root, "nan.csv", [("A", 0, 0, 0, 1, 0, "nan", 1, 0)])
    refused(p, "proxy_displacement_m is not finite: 'nan'", "NaN")
    p = write(root, "emptymargin.csv", [("A", 0, 0, 0, 1, 0, "", 1, 0)])
    refused(p, "proxy_lift is 1 but its displacement or rotation is empty", "lift without a margin")
    p = os.path.join(root, "empty.csv")
    open(p, "w").write(HEAD)
    refused(p, "no candidates", "header only")
    refused([f1, "--baseline", "best"], "unknown rule 'best'", "unknown baseline")
    refused(os.path.join(root, "missing.csv"), "missing.csv: cannot read", "missing file")

if failures:
    print("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
print("audit-rules: all checks passed")
