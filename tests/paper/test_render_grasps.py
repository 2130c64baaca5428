"""render-grasps on a small synthetic scene: PNGs of the right size, a contact sheet, stale scenes
skipped; a malformed or non-finite scene and a missing folder fail with one line naming the file."""
import json
import os
import struct
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_fixture  # noqa: E402

script = sys.argv[1]


def run(*args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", head[16:24])


def one_line_naming(r, name):
    assert r.returncode == 1, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0], r.stderr


with tempfile.TemporaryDirectory() as d:
    res = os.path.join(d, "results")
    scenes = os.path.join(res, "scenes")
    os.makedirs(os.path.join(scenes, "random_grasp"))
    scene_fixture.write(os.path.join(scenes, "cube__p0.json"))
    scene_fixture.write(os.path.join(scenes, "cube__p1.json"), placement=1, lift=True)
    scene_fixture.write(os.path.join(scenes, "old__p0.json"), obj="old", seed=7)  # another run's
    scene_fixture.write(os.path.join(scenes, "random_grasp", "cube__p0.json"))
    with open(os.path.join(res, "summary.json"), "w") as f:
        json.dump({"seed": 1}, f)
    with open(os.path.join(res, "reproduce.csv"), "w") as f:
        f.write("object,placement\ncube,0\ncube,1\nold,0\n")
    r = run("--results", res)
    assert r.returncode == 0, r.stderr
    assert "skipped 1 scene" in r.stdout, r.stdout
    figs = os.path.join(res, "figures")
    for p in ("grasps/cube__p0.png", "grasps/cube__p1.png", "grasps/random_grasp/cube__p0.png"):
        path = os.path.join(figs, p)
        w, h = png_size(path)
        assert (w, h) == (600, 300), (p, w, h)
        assert 3000 < os.path.getsize(path) <= 80 * 1024, (p, os.path.getsize(path))
    assert not os.path.exists(os.path.join(figs, "grasps", "old__p0.png"))
    # contact sheets: the placement-0 trials only (one picture here)
    w, h = png_size(os.path.join(figs, "grasps.png"))
    assert w > 0 and h > 0
    assert os.path.exists(os.path.join(figs, "grasps_random_grasp.png"))
    # the picture is not blank: the hand's orange is in it
    try:
        from PIL import Image
        im = Image.open(os.path.join(figs, "grasps", "cube__p0.png")).convert("RGB")
        px = list(im.getdata())
        orange = sum(1 for (r_, g, b) in px if r_ > 150 and 60 < g < 160 and b < 80)
        blue = sum(1 for (r_, g, b) in px if b > 120 and r_ < 100)
        assert orange > 500 and blue > 500, (orange, blue)
    except ImportError:
        pass

    # malformed JSON → one line naming the file, exit 1
    bad = os.path.join(scenes, "broken__p0.json")
    with open(bad, "w") as f:
        f.write('{"format_version": 1, "object": ')
    one_line_naming(run("--results", res), "broken__p0.json")
    # NaN in the cloud
    s = scene_fixture.scene()
    s["cloud"]["points"][4] = float("nan")
    with open(bad, "w") as f:
        json.dump(s, f)  # writes NaN
    one_line_naming(run("--results", res), "broken__p0.json")
    # a missing field
    s = scene_fixture.scene()
    del s["grasp"]["hand_mesh"]
    with open(bad, "w") as f:
        json.dump(s, f)
    r = run("--results", res)
    one_line_naming(r, "broken__p0.json")
    assert "hand_mesh" in r.stderr
    os.remove(bad)
    # a missing folder
    one_line_naming(run("--results", os.path.join(d, "nowhere")), "nowhere")
    os.makedirs(os.path.join(d, "empty"))
    one_line_naming(run("--results", os.path.join(d, "empty")), "scenes")
    # --scenes on one folder
    r = run("--scenes", os.path.join(scenes, "random_grasp"), "--out", os.path.join(d, "out"), "--sheet",
            os.path.join(d, "sheet.png"))
    assert r.returncode == 0, r.stderr
    assert os.path.exists(os.path.join(d, "out", "cube__p0.png")) and os.path.exists(os.path.join(d, "sheet.png"))
    # --scenes and --out without --sheet: the sheet goes to SCENES/../figures/grasps.png, created if missing
    lone = os.path.join(d, "lone", "scenes")
    os.makedirs(lone)
    scene_fixture.write(os.path.join(lone, "cube__p0.json"))
    r = run("--scenes", lone, "--out", os.path.join(d, "lone_png"))
    assert r.returncode == 0, r.stderr
    assert os.path.exists(os.path.join(d, "lone_png", "cube__p0.png"))
    assert os.path.exists(os.path.join(d, "lone", "figures", "grasps.png"))
    # the title: the held diagnostic beside a failed verdict, when the scene records it
    import importlib.machinery
    import importlib.util
    loader = importlib.machinery.SourceFileLoader("render_grasps", script)
    spec = importlib.util.spec_from_loader("render_grasps", loader)
    rg = importlib.util.module_from_spec(spec)
    loader.exec_module(rg)
    path = os.path.join(d, "held.json")
    raw = scene_fixture.scene()
    scene_fixture.write(path)
    title = rg.title_of(rg.load_scene(path))[0]  # an older scene: no held key
    assert "FAILED" in title and "held" not in title, title
    for held, expect in ((True, True), (False, False)):
        raw["verdict"]["held"] = held
        with open(path, "w") as f:
            json.dump(raw, f)
        title = rg.title_of(rg.load_scene(path))[0]
        assert title.endswith("FAILED (held after re-seating)") == expect, title
print("ok")
