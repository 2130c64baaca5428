"""make-report on generated results: writes the report with the numbers of the files; refuses missing input."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_fixture  # noqa: E402

script = sys.argv[1]


def write_placements5(res, **extra):
    """A five-placement run's summary.json (2/5 lift, 1/5 strict) in RES/placements5/."""
    s5 = {"objects": ["jug"], "placements": 5, "seed": 3, "motor": "after-arrival",
          "lift": {"successes": 2, "trials": 5, "rate": 0.4, "wilson95": [0.1176, 0.7693]},
          "strict": {"successes": 1, "trials": 5, "rate": 0.2, "wilson95": [0.0362, 0.6245]}}
    s5.update(extra)
    json.dump(s5, open(os.path.join(res, "placements5", "summary.json"), "w"))


def report_with(summary, res, out):
    """Writes SUMMARY as RES/summary.json, runs make-report and returns the report's text."""
    json.dump(summary, open(os.path.join(res, "summary.json"), "w"))
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return open(out).read()


header = ("object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,cloud_points,grasps,grasp_type,example,likelihood,"
          "success_lift,success_strict,displacement_m,rotation_deg,reason,infer_s,trial_s\n")
with tempfile.TemporaryDirectory() as d:
    res = os.path.join(d, "results")
    os.makedirs(res)
    with open(os.path.join(res, "reproduce.csv"), "w") as f:
        f.write(header)
        f.write("jug,0,0,0,0,0.25,5000,10,handle,1,121.2,1,1,0.01,2,,8,4\n")
        f.write("cup,0,0,0,0,0.28,5000,10,rim,0,99.0,0,0,0.2,1,moved 20.0 cm during the hold,8,1\n")
        f.write("vase,0,0,0,0,0.24,5000,10,pinch,2,98.0,1,0,0.03,5,turned 16 deg under the +x disturbance,8,4\n")
    summary = {"objects": ["jug", "cup", "vase"], "placements": 1, "seed": 3, "wall_s": 42.0,
               "lift": {"successes": 2, "trials": 3, "rate": 2 / 3, "wilson95": [0.2077, 0.9385]},
               "strict": {"successes": 1, "trials": 3, "rate": 1 / 3, "wilson95": [0.0615, 0.7923]}}
    json.dump(summary, open(os.path.join(res, "summary.json"), "w"))
    out = os.path.join(d, "REPRODUCTION.md")
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = open(out).read()
    assert "| basin, lift + hold | 2/3 | 67 % | [21 %, 94 %] |" in text, text
    assert "| basin, strict | 1/3 | 33 % |" in text, text
    assert "| cup | 0 | rim | 99.0 | no | no | 0.280 | moved 20.0 cm during the hold |" in text, text
    assert "Not run (`basin reproduce --ablations`)" in text
    # ablations from another run (their full row differs from the success table) are flagged
    with open(os.path.join(res, "ablations.csv"), "w") as f:
        f.write("variant,lift_successes,strict_successes,trials,lift_rate,lift_low,lift_high,strict_rate\n")
        f.write("full,1,0,3,0.3333,0.0615,0.7923,0.0\nrandom_grasp,0,0,3,0.0,0.0,0.5615,0.0\n")
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "These ablations come from another run: its full method lifted 1/3, the success table above 2/3." \
        in open(out).read()
    with open(os.path.join(res, "ablations.csv"), "w") as f:
        f.write("variant,lift_successes,strict_successes,trials,lift_rate,lift_low,lift_high,strict_rate\n")
        f.write("full,2,1,3,0.6667,0.2077,0.9385,0.3333\n")
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "| full | 2/3 (67 %) |" in open(out).read() and "come from another run" not in open(out).read()
    os.remove(os.path.join(res, "ablations.csv"))
    assert os.path.getsize(os.path.join(res, "figures", "outcomes.png")) > 1000
    # results without scenes (older runs): said so
    assert "## Test grasps" in text and "No pictures" in text, text
    # with scenes: the contact sheet and one picture per trial that has a scene
    os.makedirs(os.path.join(res, "scenes"))
    scene_fixture.write(os.path.join(res, "scenes", "jug__p0.json"), obj="jug", seed=3, lift=True)
    scene_fixture.write(os.path.join(res, "scenes", "cup__p0.json"), obj="cup", seed=3)
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = open(out).read()
    assert "![test grasps, placement 0](results/figures/grasps.png)" in text, text
    assert "| cup | 0 | rim | no | ![cup__p0](results/figures/grasps/cup__p0.png) |" in text, text
    assert "| vase | 0 | pinch | yes | no scene |" in text, text
    assert "1 of 3 trials have no scene file" in text, text
    assert os.path.getsize(os.path.join(res, "figures", "grasps", "jug__p0.png")) > 1000
    assert "| basin, lift + hold | 2/3 | 67 % | [21 %, 94 %] |" in text, text  # the rest unchanged
    # a merged bench folder (merge-bench): its median table appears in the optimiser section
    os.makedirs(os.path.join(res, "bench"))
    with open(os.path.join(res, "bench", "summary.csv"), "w") as f:
        f.write("optimizer,object,seed,evaluations,wall_s,best_nll,success_lift,success_strict,evals_to_sa_final,budget\n"
                "sa,cup,1,100,1.0,-5.0,1,0,100,50\nceres,cup,1,80,2.0,-6.0,0,0,40,50\n")
    with open(os.path.join(res, "bench", "table.csv"), "w") as f:
        f.write("optimizer,runs,median_evaluations,median_wall_s,median_best_nll,q25_best_nll,q75_best_nll,"
                "reached_sa_final,median_evals_to_sa_final,lift,strict\n"
                "sa,1,100,1.00,-5.000,-5.000,-5.000,1/1,100,1/1,0/1\nceres,1,80,2.00,-6.000,-6.000,-6.000,1/1,40,0/1,0/1\n")
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = open(out).read()
    assert "| ceres | 1 | 80 | 2.00 | -6.000 [-6.000, -6.000] | 1/1 | 40 | 0/1 | 0/1 |" in text, text
    assert "2 runs over 1 objects × 1 seeds" in text, text
    assert "### At a reduced workload" in text and "### At the default budget" not in text, text
    # lifts paired with the annealing on the same object and seed; every optimiser complete
    assert "ceres +0/−1 of 1 (p = 1.000)" in text and "Not complete yet" not in text, text
    # a second seed for sa only: ceres is short of objects × seeds and is named
    with open(os.path.join(res, "bench", "summary.csv"), "a") as f:
        f.write("sa,cup,2,100,1.0,-5.0,0,0,100,50\n")
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = open(out).read()
    assert "Not complete yet (2 runs each expected): ceres (1);" in text, text
    assert "ceres +0/−1 of 1 (p = 1.000)" in text, text  # seed 2 has no ceres run to pair with
    with open(os.path.join(res, "bench", "summary.csv")) as f:
        lines = f.readlines()
    with open(os.path.join(res, "bench", "summary.csv"), "w") as f:
        f.writelines(lines[:-1])
    # a default-budget folder beside it gets its own table, first
    import shutil
    shutil.copytree(os.path.join(res, "bench"), os.path.join(res, "bench-default"))
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = open(out).read()
    assert text.index("### At the default budget") < text.index("### At a reduced workload"), text
    assert text.count("| ceres | 1 | 80 | 2.00 |") == 2 and "results/bench-default/summary.csv" in text, text
    # a five-placement run beside it: its rates join the success table, with its motor profile
    os.makedirs(os.path.join(res, "placements5"))
    write_placements5(res)
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = open(out).read()
    assert "| basin, lift + hold, 5 placements per object (motor `after-arrival`) | 2/5 | 40 % | [12 %, 77 %] |" in text, text
    assert "| basin, strict, 5 placements per object (motor `after-arrival`) | 1/5 | 20 % | [4 %, 62 %] |" in text, text
    with open(os.path.join(res, "placements5", "summary.json"), "w") as f:
        f.write('{"lift": 3}')
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode != 0 and "placements5/summary.json" in r.stderr, (r.returncode, r.stderr)
    # ... and a five-placement run with another contact model says which
    os.makedirs(os.path.join(res, "placements5"), exist_ok=True)
    write_placements5(res, pad_rolling_m=0.003, pad_spinning_m=0.002)
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = open(out).read()
    assert "5 placements per object (motor `after-arrival`, soft pads) | 2/5 |" in text, text
    assert "- Contact models: position bandwidth σ_p = 5 mm" in text, text  # no key: an older run
    # the contact models' σ_p is stated, and a five-placement run made with another one says so
    summary["contact_sigma_position_m"] = 0.012
    text = report_with(summary, res, out)
    assert "- Contact models: position bandwidth σ_p = 12 mm (`basin learn --sigma-position`)." in text, text
    assert "5 placements per object (motor `after-arrival`, soft pads, σ_p 5 mm) | 2/5 |" in text, text
    del summary["contact_sigma_position_m"]
    shutil.rmtree(os.path.join(res, "placements5"))
    # the motor profile and the contact model of the run are stated (no pad keys: rigid)
    assert "Motor signal: `recorded`" in text, text
    assert ("- Hand–object contacts: rigid point contacts; Coulomb friction each object's catalogue value of "
            "the time (0.5–0.8 by material).") in text, text
    summary["pad_rolling_m"], summary["pad_spinning_m"], summary["friction"] = 0.003, 0.002, "object"
    text = report_with(summary, res, out)
    assert "- Hand–object contacts: soft pads (rolling 3 mm, spinning 2 mm per newton;" in text, text
    assert "Coulomb friction each object's own (1.0 for every catalogue object" in text, text
    summary["friction"] = 0.8  # a --friction run names its value
    text = report_with(summary, res, out)
    assert "Coulomb friction μ = 0.8 for every object (`--friction`)." in text, text
    assert "start in collision" not in text and "Grip:" not in text, text  # older summaries: no such lines
    summary["start_penetration_m"], summary["tendon_max_nm"] = 0.001, 4.0
    text = report_with(summary, res, out)
    assert "the open hand at the first waypoint may hold no cloud point deeper than 1 mm." in text, text
    assert "- Grip: the tendon tension is capped at 4 N·m (`--tendon-max`)." in text, text
    # the walls' box width: a summary without it ran on 30 mm boxes; one with it names it
    assert "rings of flat boxes about 30 mm wide, one ring per chord" in text, text
    text = report_with(dict(summary, wall_box_width_m=0.0075), res, out)
    assert "rings of flat boxes about 7.5 mm wide, one ring per chord" in text, text
    # the selection steps: older summaries name none and ran per type
    assert "each grasp type's candidates ranked alone, 10 % of each kept (`--selection per-type`" in text, text
    summary["selection"] = "across-types"
    assert "all grasp types' candidates ranked together by Eq. 24 with W, as the paper's Sec. VI.E" \
        in report_with(summary, res, out)
    del summary["selection"]
    summary["start_penetration_m"] = None  # --start-penetration inf: JSON null
    assert "are pruned with the unreachable ones (a deviation from the paper): not checked in this run." \
        in report_with(summary, res, out)
    del summary["start_penetration_m"], summary["tendon_max_nm"]
    summary["ablations"], summary["jobs"] = False, 2
    assert ("(the main run alone; the ablations, if shown, came from a run of their own): 42 s on 2 cores, "
            "2 placement(s) at a time (`--jobs`).") in report_with(summary, res, out)
    # the bench rows (no pad columns: written before the pads) are flagged as another contact model
    assert "Its trials ran with rigid point contacts, not the success table's contact model" in text, text
    # the held diagnostic (newer runs): a row beside the verdicts, its explanation, and per
    # trial the held column and the re-seat; absent from older results (no row, no column)
    assert "held" not in text.split("## Ablations")[0].lower().replace("lift + hold", ""), text
    with open(os.path.join(res, "reproduce.csv"), "w") as f:
        f.write(header.rstrip("\n") + ",held,seat_displacement_m,seat_rotation_deg\n")
        f.write("jug,0,0,0,0,0.25,5000,10,handle,1,121.2,1,1,0.01,2,,8,4,1,0.004,1.5\n")
        f.write("cup,0,0,0,0,0.28,5000,10,rim,0,99.0,0,0,0.047,18.5,turned 18.5 deg during the hold,8,1,1,0.047,18.5\n")
        f.write("vase,0,0,0,0,0.24,5000,10,pinch,2,98.0,0,0,,,trial stopped,8,4,0,,\n")
    summary["held"] = {"successes": 2, "trials": 3, "rate": 2 / 3, "wilson95": [0.2077, 0.9385]}
    text = report_with(summary, res, out)
    assert "| basin, held (diagnostic, not the verdict: see below) | 2/3 | 67 % | [21 %, 94 %] |" in text, text
    assert "*Held* is a diagnostic beside it, not a verdict" in text, text
    assert "| cup | 0 | rim | 99.0 | no | no | 0.280 | turned 18.5 deg during the hold | yes | 4.7 cm, 18.5° |" in text, text
    assert "| vase | 0 | pinch | 98.0 | no | no | 0.240 | trial stopped | no | – |" in text, text
    # the randomised judge: its rates beside the nominal ones, its ranges said, its verdicts per
    # trial; a malformed entry is refused naming the file
    held_rows = open(os.path.join(res, "reproduce.csv")).read()
    with open(os.path.join(res, "reproduce.csv"), "w") as f:
        lines = held_rows.splitlines()
        f.write(lines[0] + ",rank,proxy_tried,proxy_lifted,verify_s,refined,refine_tried,judged_lift,judged_strict,"
                "judged_held,judged_displacement_m,judged_rotation_deg,judged_reason,judge_s,judge_draw\n")
        f.write(lines[1] + ",0,1,1,1,0,3,1,0,1,0.01,15.2,turned 15.2 deg,2,friction 0.6\n")
        f.write(lines[2] + ",0,1,1,1,0,3,0,0,0,0.2,1,moved 20.0 cm during the hold,2,friction 0.9\n")
        f.write(lines[3] + ",0,1,1,1,0,3,,,,,,,,\n")
    summary["judge"] = {"friction": [0.5, 1.0], "mass_fraction": 0.25, "com_offset_m": 0.005, "pad_max_m": 0.006,
                        "wrist_error": {"m": 0.002, "deg": 1.0},
                        "lift": {"successes": 1, "trials": 3, "rate": 1 / 3, "wilson95": [0.0615, 0.7923]},
                        "strict": {"successes": 0, "trials": 3, "rate": 0.0, "wilson95": [0.0, 0.5615]}}
    judged_rows = open(os.path.join(res, "reproduce.csv")).read()
    with open(os.path.join(res, "ablation_paper_method.csv"), "w") as f:  # the baseline holds the jug
        f.write(judged_rows.replace("turned 15.2 deg,2,friction 0.6", "turned 15.2 deg,2,friction 0.6").replace(
            ",1,0,1,0.01,15.2,", ",1,1,1,0.01,15.2,"))
    ab_path = os.path.join(res, "ablations.csv")
    saved_ablations = open(ab_path).read() if os.path.exists(ab_path) else None
    with open(os.path.join(res, "ablations.csv"), "w") as f:
        f.write("variant,lift_successes,strict_successes,trials,lift_rate,lift_low,lift_high,strict_rate,"
                "judged_lift_successes,judged_strict_successes\n")
        f.write("full,2,1,3,0.6667,0.2077,0.9385,0.3333,1,0\npaper_method,2,1,3,0.6667,0.2077,0.9385,0.3333,1,1\n")
    text = report_with(summary, res, out)
    assert ("| paper_method | 2/3 (67 %) | 1/3 (33 %) | [21 %, 94 %] | 1/3 (33 %) | 1/3 (33 %) | full +0/−1 (p = 1) |"
            in text), text
    assert "| full | 2/3 (67 %) | 1/3 (33 %) | [21 %, 94 %] | 1/3 (33 %) | 0/3 (0 %) | – |" in text, text
    assert ("Resampling whole objects instead of trials (a bootstrap over the 3 objects, 10 000 draws, seed 1; "
            "95 %): lift [0 %, 100 %], strict [0 %, 100 %], lift, randomised judge [0 %, 100 %], strict, randomised "
            "judge [0 %, 0 %].") in text, text
    if saved_ablations is None:
        os.remove(ab_path)
    else:
        open(ab_path, "w").write(saved_ablations)
    os.remove(os.path.join(res, "ablation_paper_method.csv"))
    assert "| basin, lift + hold, randomised judge | 1/3 | 33 % | [6 %, 79 %] |" in text, text
    assert "| basin, strict, randomised judge | 0/3 | 0 % |" in text, text
    assert "friction 0.5–1, mass ±25 %, centre of mass ±5 mm per axis, pad resistance 0–6 mm" in text, text
    assert "| jug | 0 | handle | 121.2 | yes | yes | 0.250 |  | yes | 0.4 cm, 1.5° | yes | no |" in text, text
    assert "| vase | 0 | pinch | 98.0 | no | no | 0.240 | trial stopped | no | – | – | – |" in text, text
    summary["judge"] = {"lift": "one"}
    json.dump(summary, open(os.path.join(res, "summary.json"), "w"))
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode != 0 and "judge" in r.stderr and "summary.json" in r.stderr, (r.returncode, r.stderr)
    del summary["judge"]
    open(os.path.join(res, "reproduce.csv"), "w").write(held_rows)
    summary["held"] = {"successes": "two"}
    json.dump(summary, open(os.path.join(res, "summary.json"), "w"))
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode != 0 and "held" in r.stderr and "summary.json" in r.stderr, (r.returncode, r.stderr)
    del summary["held"]
    json.dump(summary, open(os.path.join(res, "summary.json"), "w"))
    # runs kept in results/experiments/<name>/: one row each, the recorded settings that
    # differ from the main run's (a key one of them lacks is not compared; no selection
    # recorded means per type), the verdicts of its main run and of its placements5/
    assert "## Other settings" not in report_with(summary, res, out)
    exp = os.path.join(res, "experiments", "per_type")
    os.makedirs(os.path.join(exp, "placements5"))
    base = dict(summary, selection="across-types", contact_sigma_position_m=0.005)
    variant = dict(base, selection="per-type", contact_sigma_position_m=0.012,
                   held={"successes": 3, "trials": 3, "rate": 1.0, "wilson95": [0.4385, 1.0]})
    json.dump(variant, open(os.path.join(exp, "summary.json"), "w"))
    json.dump(dict(variant, placements=5, held=None, lift={"successes": 4, "trials": 15},
                   strict={"successes": 2, "trials": 15}), open(os.path.join(exp, "placements5", "summary.json"), "w"))
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 1 and "per_type/placements5/summary.json" in r.stderr and "held" in r.stderr, r.stderr
    five = dict(variant, placements=5, lift={"successes": 4, "trials": 15}, strict={"successes": 2, "trials": 15})
    del five["held"]
    json.dump(five, open(os.path.join(exp, "placements5", "summary.json"), "w"))
    os.makedirs(os.path.join(res, "experiments", "older"))
    older = {k: v for k, v in base.items() if k not in ("selection", "contact_sigma_position_m")}
    json.dump(older, open(os.path.join(res, "experiments", "older", "summary.json"), "w"))
    text = report_with(base, res, out)
    assert ("| per_type | selection per-type, σ_p 12 mm | 2/3 (67 %) | 1/3 (33 %) | 3/3 (100 %) | 4/15 (27 %) | "
            "2/15 (13 %) | – |") in text, text
    assert "| older | selection per-type | 2/3 (67 %) | 1/3 (33 %) | – | – | – | – |" in text, text
    # settings recorded only by newer runs (squeeze, types, error of execution): a run
    # that lacks them ran without them, and an error of size 0 is none whatever its draw
    os.makedirs(os.path.join(res, "experiments", "jitter", "placements5"))
    jitter = dict(five, wrist_error={"m": 0.002, "deg": 1.0, "seed": 2}, squeeze_s=0.25, types=["pinch"],
                  verify_errors={"n": 2, "m": 0.003, "deg": 2.0}, refine={"m": 0.01, "errors": 2}, proxy_mass="size",
                  refine_turn_deg=5.0)
    json.dump(jitter, open(os.path.join(res, "experiments", "jitter", "placements5", "summary.json"), "w"))
    os.makedirs(os.path.join(res, "experiments", "nojitter"))
    json.dump(dict(base, wrist_error={"m": 0.0, "deg": 0.0, "seed": 7}, squeeze_s=0.0, types="all",
                   verify_errors={"n": 0, "m": 0.01, "deg": 5.0}, refine={"m": 0.0, "errors": 7}, proxy_mass="areal",
                   refine_turn_deg=0.0),
              open(os.path.join(res, "experiments", "nojitter", "summary.json"), "w"))
    text = report_with(base, res, out)
    assert ("| jitter | selection per-type, σ_p 12 mm, squeeze 0.25 s, types pinch, error of execution 2 mm, 1°, "
            "draw 2, verification under 2 wrist errors of 3 mm, 2°, proxy mass prior size, refined on the proxy by ±10 mm "
            "moves, 2 wrist errors each, refinement turns ±5° | – | – | – | 4/15 (27 %) | 2/15 (13 %) | – |") in text, text
    assert "| nojitter | nothing recorded | " in text, text
    # a run on other walls than the main run's (one without the key: 30 mm boxes)
    os.makedirs(os.path.join(res, "experiments", "walls"))
    json.dump(dict(base, wall_box_width_m=0.0075), open(os.path.join(res, "experiments", "walls", "summary.json"), "w"))
    assert "| walls | walls of 7.5 mm boxes | " in report_with(base, res, out)
    assert "| nojitter | walls of 30 mm boxes | " in report_with(dict(base, wall_box_width_m=0.0075), res, out)
    shutil.rmtree(os.path.join(res, "experiments", "walls"))
    # the size of the refinement's wrist errors: refine_error in newer runs, the verification's
    # error size (verify_errors) in older ones; compared where a refinement with errors ran
    refined = dict(base, refine={"m": 0.02, "errors": 2})
    for name, extra in (("errsize", {"refine_error": {"m": 0.004, "deg": 2.0}}),
                        ("errsize_old", {"verify_errors": {"n": 0, "m": 0.004, "deg": 2.0}}),
                        ("errsize_none", {"refine_error": {"m": 0.004, "deg": 2.0}, "refine": {"m": 0.02, "errors": 0}})):
        os.makedirs(os.path.join(res, "experiments", name))
        json.dump(dict(refined, **extra), open(os.path.join(res, "experiments", name, "summary.json"), "w"))
    text = report_with(refined, res, out)
    assert "| errsize | refinement errors of 4 mm, 2° | " in text, text
    assert "| errsize_old | refinement errors of 4 mm, 2° | " in text, text
    assert "| errsize_none | refined on the proxy by ±20 mm moves, 0 wrist errors each | " in text, text
    for name in ("errsize", "errsize_old", "errsize_none"):
        shutil.rmtree(os.path.join(res, "experiments", name))
    # the set-up names the verification and its errors when the main run had them
    text = report_with(dict(base, verify_top=5, verify_errors={"n": 2, "m": 0.003, "deg": 2.0}), res, out)
    assert "`--verify 5`" in text and "under 2 wrist errors of 3 mm and 2° (`--verify-errors 2`)" in text, text
    assert "a mass from the dev objects' areal density" in text, text  # no prior recorded: the areal one
    text = report_with(dict(base, verify_top=5, proxy_mass="size"), res, out)
    assert "a mass from a size-aware prior fitted on the dev objects, `--proxy-mass size`" in text, text
    assert "Local refinement" not in text, text  # none recorded: none stated
    text = report_with(dict(base, refine={"m": 0.01, "errors": 2}), res, out)
    assert "- Local refinement (basin's, past the paper; `--refine 0.01`)" in text and "±10 mm" in text, text
    assert "--refine-turn-deg" not in text, text  # no turns recorded: none stated
    def stated_and_refused(summary, sentence, key, malformed):
        """The set-up states SUMMARY's experiment by SENTENCE; KEY = MALFORMED is refused (exit 1)."""
        text = report_with(summary, res, out)
        assert sentence in text, text
        json.dump(dict(summary, **{key: malformed}), open(os.path.join(res, "summary.json"), "w"))
        r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
        assert r.returncode == 1 and f"{key} = {malformed!r}" in r.stderr, (r.returncode, r.stderr)
        return text

    text = stated_and_refused(dict(base, refine={"m": 0.01, "errors": 2}, refine_turn_deg=5.0),
                              "With `--refine-turn-deg 5` (an experiment): six more copies, turned ±5°", "refine_turn_deg", "five")
    assert "--refine-margin" not in text, text  # no margin recorded: none stated
    stated_and_refused(dict(base, refine={"m": 0.02, "errors": 2}, refine_margin=0.5),
                       "With `--refine-margin 0.5` (an experiment): a plan that lifts the proxy every time", "refine_margin", "half")
    text = report_with(dict(base, verify_top=5), res, out)
    assert "--proxy-light" not in text, text  # no light proxy recorded: none stated
    assert "--proxy-handle-depth" not in text, text  # no handle depth recorded: none stated
    stated_and_refused(dict(base, verify_top=5, proxy_light=0.3),
                       "With `--proxy-light 0.3` (an experiment): each grasp is also tried once", "proxy_light", "light")
    stated_and_refused(dict(base, verify_top=5, proxy_handle_depth=0.01),
                       "With `--proxy-handle-depth 0.01` (an experiment): the proxy's handle boxes also fill 10 mm",
                       "proxy_handle_depth", "deep")
    json.dump(dict(base, refine={"m": "one"}), open(os.path.join(res, "summary.json"), "w"))
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 1 and "refine" in r.stderr, (r.returncode, r.stderr)
    json.dump(base, open(os.path.join(res, "summary.json"), "w"))
    for name in ("jitter", "nojitter"):
        shutil.rmtree(os.path.join(res, "experiments", name))
    assert text.index("## Other settings") < text.index("## Ablations"), text
    with open(os.path.join(res, "experiments", "older", "summary.json"), "w") as f:
        f.write("{")
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 1 and "older/summary.json" in r.stderr, (r.returncode, r.stderr)
    import shutil
    shutil.rmtree(os.path.join(res, "experiments"))
    json.dump(summary, open(os.path.join(res, "summary.json"), "w"))
    # a malformed scene fails the report with a line naming it
    with open(os.path.join(res, "scenes", "cup__p0.json"), "w") as f:
        f.write("{")
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 1 and "cup__p0.json" in r.stderr, (r.returncode, r.stderr)
    os.remove(os.path.join(res, "scenes", "cup__p0.json"))
    os.remove(os.path.join(res, "summary.json"))
    r = subprocess.run([sys.executable, script, "--results", res, "--out", out], capture_output=True, text=True)
    assert r.returncode == 1 and "summary.json" in r.stderr, (r.returncode, r.stderr)
# the sign test against its definition: 2·Σ_{i≤4} C(19, i) / 2^19 = 2·5036/524288
from importlib.machinery import SourceFileLoader
report = SourceFileLoader("make_report", script).load_module()
assert abs(report.sign_test_p(15, 4) - 2 * 5036 / 2 ** 19) < 1e-12
assert report.sign_test_p(3, 3) == 1.0 and report.sign_test_p(0, 0) == 1.0
print("ok")
