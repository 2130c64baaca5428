"""proxy-factorial on synthetic proxy_factorial CSVs: its counts against a direct recount of a
random table (fixed seed), split over two files, and the refusals (a missing object row, a bad
verdict, a body twice, a missing column or file), each one line naming the file or trial, exit 2,
no JSON left behind."""
import json
import os
import random
import subprocess
import sys
import tempfile

script = sys.argv[1]
HEAD = ("object,placement,seed,grasp_type,body,mass_kg,success_lift,held,seat_displacement_m,seat_rotation_deg,"
        "displacement_m,rotation_deg,contacts,shapes\n")


def call(*args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)


def write(path, rows):
    with open(path, "w") as f:
        f.write(HEAD)
        for o, p, s, t, b, lift, rot in rows:
            f.write(f"{o},{p},{s},{t},{b},0.5,{lift},1,0.01,{rot},0.01,{rot},5,40\n")


failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


with tempfile.TemporaryDirectory() as root:
    rng = random.Random(7)
    bodies = ["O", "P", "F"]
    trials = [(f"obj{i % 5}", i // 5, seed, rng.choice(["rim", "handle"])) for seed in (19, 20) for i in range(15)]
    rows, table = [], {}
    for o, p, s, t in trials:
        for b in bodies:
            lift, rot = rng.random() < 0.7, round(rng.uniform(0, 30), 3)
            rows.append((o, p, s, t, b, int(lift), rot))
            table[(s, o, p, b)] = (lift, rot)
    a, b2 = os.path.join(root, "a.csv"), os.path.join(root, "b.csv")
    write(a, [r for r in rows if r[2] == 19])
    write(b2, [r for r in rows if r[2] == 20])
    out = os.path.join(root, "out.json")
    r = call(a, b2, "--json", out)
    check(r.returncode == 0, f"good input: exit {r.returncode}: {r.stderr}")
    got = json.load(open(out))
    check(got["trials"] == 30, f"trials {got['trials']}")
    for body in ("P", "F"):
        for ty in (None, "rim", "handle"):
            keys = [(s, o, p) for o, p, s, t in trials if ty is None or t == ty]
            want = {"trials": len(keys), "lifts": 0, "object_lifts": 0, "agree": 0, "optimistic": 0, "pessimistic": 0,
                    "both_lift": 0, "stiller": 0}
            for s, o, p in keys:
                lo, ro = table[(s, o, p, "O")]
                lb, rb = table[(s, o, p, body)]
                want["lifts"] += lb
                want["object_lifts"] += lo
                want["agree"] += lo == lb
                want["optimistic"] += lb and not lo
                want["pessimistic"] += lo and not lb
                want["both_lift"] += lo and lb
                want["stiller"] += lo and lb and rb < ro
            have = got["all"][body] if ty is None else got["by_type"][ty][body]
            check(have == want, f"{body} {ty}: {have} != {want}")
    check("agree" in r.stdout and "grasp type rim" in r.stdout, "the printed table")

    def refused(name, text, expect):
        path = os.path.join(root, name)
        with open(path, "w") as f:
            f.write(text)
        j = os.path.join(root, name + ".json")
        r = call(path, "--json", j)
        ok = r.returncode == 2 and expect in r.stderr and len(r.stderr.strip().splitlines()) == 1 and not os.path.exists(j)
        check(ok, f"{name}: exit {r.returncode}, stderr {r.stderr!r}, wanted {expect!r}")

    refused("no_object.csv", HEAD + "cup,0,1,rim,P,0.5,1,1,0,0,0,0,1,1\n", "cup p0 seed 1: no row for the object")
    refused("bad_lift.csv", HEAD + "cup,0,1,rim,O,0.5,yes,1,0,0,0,0,1,1\n", "bad_lift.csv:2: success_lift 'yes'")
    refused("bad_rot.csv", HEAD + "cup,0,1,rim,O,0.5,1,1,0,0,0,abc,1,1\n", "bad_rot.csv:2: rotation_deg 'abc'")
    refused("twice.csv", HEAD + "cup,0,1,rim,O,0.5,1,1,0,0,0,1,1,1\ncup,0,1,rim,O,0.5,1,1,0,0,0,1,1,1\n",
            "twice.csv:3: body O twice")
    refused("no_column.csv", "object,placement,seed,body,success_lift,rotation_deg\ncup,0,1,O,1,2\n",
            "no_column.csv: missing column grasp_type")
    refused("empty.csv", HEAD, "empty.csv: no rows")
    r = call(os.path.join(root, "missing.csv"))
    check(r.returncode == 2 and "missing.csv" in r.stderr, f"missing file: exit {r.returncode} {r.stderr!r}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("proxy-factorial: all checks passed")
