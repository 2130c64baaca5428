"""make-report's "Where the failures are" section on generated results: the failed trials split
by the held diagnostic, the per-plan count of lifts over a nominal run and its wrist-error
replays (matched by their plans, not by name), and the dev audits' choice among the top K, every
number worked out by hand below; the section is absent without its files, the target sentence
only when a rate is under 80 %, and malformed input is refused naming the file."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

script = sys.argv[1]
HEAD = ("object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,cloud_points,grasps,grasp_type,example,likelihood,"
        "success_lift,success_strict,displacement_m,rotation_deg,reason,infer_s,trial_s,held,seat_displacement_m,"
        "seat_rotation_deg\n")
AUDIT = ("object,placement,rank,executed,grasp_type,example,likelihood,proxy_made,proxy_lift,proxy_held,"
         "proxy_displacement_m,proxy_rotation_deg,object_lift,object_held,object_displacement_m,object_rotation_deg\n")
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def summary(rate, **extra):
    s = {"objects": ["jug", "cup"], "placements": 1, "seed": 1, "wall_s": 1.0,
         "lift": {"successes": 1, "trials": 2, "rate": rate, "wilson95": [0.1, 0.9]},
         "strict": {"successes": 1, "trials": 2, "rate": rate, "wilson95": [0.1, 0.9]}}
    s.update(extra)
    return s


def write_run(folder, s, rows):
    """rows: (object, placement, type, likelihood, lift, held, displacement, seat rotation)."""
    os.makedirs(folder, exist_ok=True)
    json.dump(s, open(os.path.join(folder, "summary.json"), "w"))
    with open(os.path.join(folder, "reproduce.csv"), "w") as f:
        f.write(HEAD)
        for o, p, t, like, lift, held, disp, seat in rows:
            f.write(f"{o},{p},0,0,0,0.25,5000,10,{t},0,{like},{lift},{lift},{disp},1,,1,1,{held},{disp},{seat}\n")


def write_audit(folder, rows):
    """rows: (object, placement, rank, type, proxy_lift, object_lift)."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "audit.csv"), "w") as f:
        f.write(AUDIT)
        for o, p, r, t, pl, ol in rows:
            f.write(f"{o},{p},{r},0,{t},0,100,1,{pl},{pl},0.01,2,{ol},{ol},0.01,2\n")


def report(res, out):
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    return r, (open(out).read() if r.returncode == 0 else "")


def section(text):
    start = text.find("## Where the failures are")
    return text[start:text.index("## Ablations")] if start >= 0 else ""


with tempfile.TemporaryDirectory() as d:
    res, out = os.path.join(d, "results"), os.path.join(d, "R.md")
    main_rows = [("jug", 0, "handle", 101.0, 1, 1, 0.01, 5.0), ("cup", 0, "rim", 99.0, 0, 0, 0.2, 90.0)]
    write_run(res, summary(0.5), main_rows)
    # The main run alone, held columns present: the failures part only, of the main run.
    r, text = report(res, out)
    check(r.returncode == 0, f"main run only: {r.returncode} {r.stderr}")
    sec = section(text)
    check("**The failures** (`results/reproduce.csv`, 2 trials): 1 failed the verdict." in sec, sec)
    check("is not reached" in sec and "How much a verdict is a draw" not in sec, sec)

    # Five placements: 6 trials, 4 failed; re-seated 2 (20 and 30 deg: median 25), not held 2
    # (one ended 20 cm away, one 5 cm); by type handle 1/2, pinch 1/3, rim 0/1; jug 1/3, cup 1/3.
    p5 = [("jug", 0, "handle", 110.0, 1, 1, 0.01, 4.0), ("jug", 1, "handle", 111.0, 0, 1, 0.06, 20.0),
          ("jug", 2, "rim", 112.0, 0, 0, 0.2, 100.0), ("cup", 0, "pinch", 113.0, 1, 1, 0.0, 1.0),
          ("cup", 1, "pinch", 114.0, 0, 1, 0.03, 30.0), ("cup", 2, "pinch", 115.0, 0, 0, 0.05, 10.0)]
    write_run(os.path.join(res, "placements5"), summary(1 / 3, placements=3), p5)
    r, text = report(res, out)
    sec = section(text)
    check(r.returncode == 0, f"five placements: {r.stderr}")
    check("**The failures** (`placements5/reproduce.csv`, 6 trials): 4 failed the verdict." in sec, sec)
    check("- 2 came up with the hand and were then held" in sec and "(re-seat 20–30°, median 25°)" in sec, sec)
    check("- 2 did not stay in the hand" in sec and "(1 of them ended ≥ 10 cm" in sec, sec)
    check("(lifted / chosen): handle 1/2, pinch 1/3, rim 0/1." in sec, sec)
    check("Lifted in fewer than half of their trials: jug 1/3, cup 1/3." in sec, sec)

    # A nominal run and two wrist-error replays of its plans (matched by plans: the replays are
    # named so that they sort before it), plus an error run of other plans (ignored).
    # Lifts nominal 1,0,1,0,1,0; draw a 1,0,0,0,1,1; draw b 1,0,1,0,0,0 -> per plan 3,0,2,0,2,1:
    # every 1, none 2, some 3; per execution 3, 3, 2.
    exp = os.path.join(res, "experiments")
    nominal = [(o, p, t, like + 50, lift, h, disp, seat) for o, p, t, like, lift, h, disp, seat in p5]
    nominal = [row[:4] + (lift,) + row[5:] for row, lift in zip(nominal, (1, 0, 1, 0, 1, 0))]
    write_run(os.path.join(exp, "zz_nominal", "placements5"), summary(0.5), nominal)
    err = {"m": 0.002, "deg": 1.0, "seed": 1}
    for name, lifts, seed in (("a_draw", (1, 0, 0, 0, 1, 1), 1), ("b_draw", (1, 0, 1, 0, 0, 0), 2)):
        rows = [row[:4] + (lift,) + row[5:] for row, lift in zip(nominal, lifts)]
        write_run(os.path.join(exp, name, "placements5"), summary(0.5, wrist_error=dict(err, seed=seed)), rows)
    other = [row[:3] + (row[3] + 1,) + row[4:] for row in nominal]
    write_run(os.path.join(exp, "c_other_plans", "placements5"), summary(0.5, wrist_error=err), other)
    r, text = report(res, out)
    sec = section(text)
    check(r.returncode == 0, f"draws: {r.stderr}")
    check("| `experiments/zz_nominal/placements5` (6) | 2 mm, 1° | 3, 3, 2 | 1 | 2 | 3 |" in sec, sec)
    check(sec.count("| `experiments/") == 1, f"only the matched replays form a row: {sec}")

    # Dev audits: seed1 (A: proxy 0,1 / object 0,1; B: proxy 0,0 / object 0,1) and seed2 (C,
    # pinch: proxy 1,1 / object 0,1); folders that are not seed<N> are ignored.
    # Oracle 3/3; rank 1 lifts 0/3; first-lift 1/3 (A), +1/-0; with a proxy lift 2 trials, the
    # executed lifts 1/2; none lifts the proxy in 1 (B): the best lifts 0/1, one would have in 1.
    # Proxy lifts -> object: pinch 1/2 (C), rim 1/1 (A's rank 1); refused: pinch none, rim 1/3.
    audits = os.path.join(res, "dev", "audit")
    write_audit(os.path.join(audits, "seed1"), [("A", 0, 0, "rim", 0, 0), ("A", 0, 1, "rim", 1, 1),
                                                ("B", 0, 0, "rim", 0, 0), ("B", 0, 1, "rim", 0, 1)])
    write_audit(os.path.join(audits, "seed2"), [("C", 0, 0, "pinch", 1, 0), ("C", 0, 1, "pinch", 1, 1)])
    write_audit(os.path.join(audits, "per_type2_seed1"), [("Z", 0, 0, "rim", 1, 1)])
    r, text = report(res, out)
    sec = section(text)
    check(r.returncode == 0, f"audits: {r.stderr}")
    check("**What choosing among the top 2 can do**" in sec and "seed1, seed2;" in sec and "3 trials):" in sec, sec)
    check("lifts the object in 3/3 (100 %) of the trials; the paper's choice (the best) lifts 0/3 (0 %), "
          "the verification's 1/3 (33 %) (+1/−0 against the best)." in sec, sec)
    check("(2 trials) the one executed lifts the object in 1/2 (50 %); when none does (1 trials) the best is "
          "executed and lifts 0/1 (0 %), though one of the 2 would have in 1." in sec, sec)
    check("(by type): pinch 1/2 (50 %), rim 1/1 (100 %); one the proxy refuses: pinch –, rim 1/3 (33 %)." in sec, sec)

    # Rates at or above 80 %: the section stays, the target sentence goes.
    json.dump(summary(0.8), open(os.path.join(res, "summary.json"), "w"))
    json.dump(summary(0.9, placements=3), open(os.path.join(res, "placements5", "summary.json"), "w"))
    r, text = report(res, out)
    check(r.returncode == 0 and "## Where the failures are" in text and "is not reached" not in section(text),
          f"target met: {r.stderr} {section(text)}")

    # Malformed input: a bad audit flag, a bad held flag; each names its file, exit 1.
    shutil.copy(os.path.join(audits, "seed2", "audit.csv"), os.path.join(d, "keep.csv"))
    with open(os.path.join(audits, "seed2", "audit.csv"), "a") as f:
        f.write("D,0,0,0,rim,0,100,1,2,0,0.01,2,0,0,0.01,2\n")
    r, _ = report(res, out)
    check(r.returncode == 1 and "seed2/audit.csv:4" in r.stderr and "proxy_lift" in r.stderr, r.stderr)
    shutil.copy(os.path.join(d, "keep.csv"), os.path.join(audits, "seed2", "audit.csv"))
    bad = [p5[0][:5] + (2,) + p5[0][6:]] + p5[1:]
    write_run(os.path.join(res, "placements5"), summary(1 / 3, placements=3), bad)
    r, _ = report(res, out)
    check(r.returncode == 1 and "placements5/reproduce.csv:2" in r.stderr and "held" in r.stderr, r.stderr)

    bad = p5[:1] + [p5[1][:7] + ("x",)] + p5[2:]  # a re-seat that is not a number
    write_run(os.path.join(res, "placements5"), summary(1 / 3, placements=3), bad)
    r, _ = report(res, out)
    check(r.returncode == 1 and "placements5/reproduce.csv:3" in r.stderr and "seat_rotation_deg" in r.stderr
          and "Traceback" not in r.stderr, r.stderr)
    # No held column, no experiments, no audits: no section.
    shutil.rmtree(os.path.join(res, "placements5"))
    shutil.rmtree(exp)
    shutil.rmtree(audits)
    with open(os.path.join(res, "reproduce.csv"), "w") as f:
        f.write(HEAD.rsplit(",held", 1)[0] + "\n")
        f.write("jug,0,0,0,0,0.25,5000,10,handle,0,101,1,1,0.01,1,,1,1\n")
    r, text = report(res, out)
    check(r.returncode == 0 and "## Where the failures are" not in text, f"no files, no section: {r.stderr}")

if failures:
    for f in failures:
        print("FAIL:", f)
    sys.exit(1)
print("make-report gap section: all checks passed")
