"""plot-traces on generated traces: writes PNG and SVG per object; refuses bad input."""
import os
import subprocess
import sys
import tempfile

script = sys.argv[1]
header = "iteration,evaluations,best,current,control,elapsed_s\n"
with tempfile.TemporaryDirectory() as d:
    os.makedirs(os.path.join(d, "traces"))
    for opt in ("sa", "crs2"):
        for seed in range(3):
            with open(os.path.join(d, "traces", f"{opt}__mug_round__seed{seed}.csv"), "w") as f:
                f.write(header)
                for i in range(50):
                    f.write(f"{i},{(i + 1) * 10},{100.0 / (i + 1 + seed)},{101.0 / (i + 1)},0.5,{0.01 * i}\n")
    r = subprocess.run([sys.executable, script, d], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    for stem in ("traces_plot_mug_round", "traces_plot_all_objects"):
        for ext in ("png", "svg"):
            p = os.path.join(d, f"{stem}.{ext}")
            assert os.path.getsize(p) > 1000, p
    # malformed input: a wrong header fails with a one-line message naming the file
    with open(os.path.join(d, "traces", "sa__bad__seed0.csv"), "w") as f:
        f.write("a,b,c\n1,2,3\n")
    r = subprocess.run([sys.executable, script, d], capture_output=True, text=True)
    assert r.returncode == 1 and "sa__bad__seed0.csv" in r.stderr, (r.returncode, r.stderr)
    # empty folder
    with tempfile.TemporaryDirectory() as e:
        r = subprocess.run([sys.executable, script, e], capture_output=True, text=True)
        assert r.returncode == 1 and "no trace files" in r.stderr, r.stderr
print("ok")
