"""merge-bench on two synthetic shards: concatenates, recomputes evals_to_sa_final from the
traces across shards (brute force over the trace rows), writes the median table, refuses
duplicated runs, missing shards and non-numeric traces."""
import csv
import os
import subprocess
import sys
import tempfile

script = sys.argv[1]
HEAD = ("optimizer,object,seed,evaluations,wall_s,best_nll,success_lift,success_strict,evals_to_sa_final,"
        "objective_best,gradient_evaluations,budget,infer_s,trial_s,grasp_type,displacement_m,rotation_deg,reason\n")
THEAD = "iteration,evaluations,best,current,control,elapsed_s\n"


def shard(root, name, opt, runs, bests, trials=True):
    d = os.path.join(root, name)
    os.makedirs(os.path.join(d, "traces"))
    with open(os.path.join(d, "summary.csv"), "w") as f:
        f.write(HEAD)
        for (obj, seed), nll in runs.items():
            lift = ("1" if nll < -10 else "0") if trials else ""
            final = bests[(obj, seed)][-1]  # objective_best: the trace's final best, as bench writes it
            f.write(f"{opt},{obj},{seed},1000,1.5,{nll},{lift},{lift},,{final},0,500,1,1,handle,0,0,\n")
            with open(os.path.join(d, "traces", f"{opt}__{obj}__seed{seed}.csv"), "w") as t:
                t.write(THEAD)
                for i, b in enumerate(bests[(obj, seed)]):
                    t.write(f"{i},{(i + 1) * 100},{b},{b},1,{0.1 * i}\n")
    return d


with tempfile.TemporaryDirectory() as root:
    runs = {("cup", 1): -12.0, ("cup", 2): -8.0, ("jug", 1): -11.0}
    sa_b = {("cup", 1): [-1, -5, -9], ("cup", 2): [-2, -4, -6], ("jug", 1): [-3, -3, -7]}
    ce_b = {("cup", 1): [-2, -9.5, -10], ("cup", 2): [-1, -2, -3], ("jug", 1): [-7, -8, -8]}
    a = shard(root, "a", "sa", runs, sa_b)
    b = shard(root, "b", "ceres", runs, ce_b, trials=False)
    out = os.path.join(root, "merged")
    r = subprocess.run([sys.executable, script, a, b, "--out", out, "--no-plots"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(open(os.path.join(out, "summary.csv"))))
    assert len(rows) == 6, rows
    got = {(r["optimizer"], r["object"], r["seed"]): r["evals_to_sa_final"] for r in rows}
    # brute force: first row whose best <= the sa run's final best
    for (obj, seed) in runs:
        target = sa_b[(obj, seed)][-1]
        for opt, bests in (("sa", sa_b), ("ceres", ce_b)):
            hit = next((str((i + 1) * 100) for i, x in enumerate(bests[(obj, seed)]) if x <= target), "")
            assert got[(opt, obj, str(seed))] == hit, (opt, obj, seed, got[(opt, obj, str(seed))], hit)
    table = {r["optimizer"]: r for r in csv.DictReader(open(os.path.join(out, "table.csv")))}
    assert table["sa"]["median_best_nll"] == "-11.000", table["sa"]
    assert table["sa"]["lift"] == "2/3", table["sa"]
    assert table["ceres"]["lift"] == "not run", table["ceres"]
    assert table["ceres"]["reached_sa_final"] == "2/3", table["ceres"]
    # A sweep merged in parts: sa alone first (thinned traces kept), then that output as a
    # shard beside ceres. Without sa's full trace the target is its summary's objective_best,
    # and the sa rows keep the values of the first merge: the same numbers as in one go.
    part = os.path.join(root, "part")
    r = subprocess.run([sys.executable, script, a, "--out", part, "--no-plots", "--keep-traces", "2"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    thinned = os.listdir(os.path.join(part, "traces-thinned"))
    assert sorted(thinned) == sorted(f"sa__{o}__seed{s}.csv" for o, s in runs), thinned
    for f in thinned:
        t = list(csv.DictReader(open(os.path.join(part, "traces-thinned", f))))
        assert len(t) == 2 and t[0]["evaluations"] == "100" and t[1]["evaluations"] == "300", t
    whole = os.path.join(root, "whole")
    r = subprocess.run([sys.executable, script, part, b, "--out", whole, "--no-plots"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    again = {(r["optimizer"], r["object"], r["seed"]): r["evals_to_sa_final"]
             for r in csv.DictReader(open(os.path.join(whole, "summary.csv")))}
    assert again == got, (again, got)
    r = subprocess.run([sys.executable, script, a, "--out", part, "--no-plots", "--keep-traces", "1"], capture_output=True, text=True)
    assert r.returncode == 1 and "--keep-traces" in r.stderr, r.stderr
    # the same run in two shards
    r = subprocess.run([sys.executable, script, a, a, "--out", out, "--no-plots"], capture_output=True, text=True)
    assert r.returncode == 1 and "twice" in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    # a missing shard
    r = subprocess.run([sys.executable, script, os.path.join(root, "nope"), "--out", out], capture_output=True, text=True)
    assert r.returncode == 1 and "nope" in r.stderr, r.stderr
    # a NaN in a trace names the file
    with open(os.path.join(b, "traces", "ceres__cup__seed1.csv"), "a") as t:
        t.write("9,1000,nan,0,1,1\n")
    r = subprocess.run([sys.executable, script, a, b, "--out", out, "--no-plots"], capture_output=True, text=True)
    assert r.returncode == 1 and "ceres__cup__seed1.csv" in r.stderr, r.stderr
print("ok")
