"""A small synthetic scene file (the format of eval::scene_json) for the paper script tests."""
import json
import math


def box(cx, cy, cz, hx, hy, hz):
    v, t = [], []
    for i in range(8):
        v += [cx + (hx if i & 1 else -hx), cy + (hy if i & 2 else -hy), cz + (hz if i & 4 else -hz)]
    for f in ((0, 2, 6, 4), (1, 5, 7, 3), (0, 4, 5, 1), (2, 3, 7, 6), (0, 1, 3, 2), (4, 6, 7, 5)):
        t += [f[0], f[1], f[2], f[0], f[2], f[3]]
    return v, t


def scene(obj="cube", placement=0, seed=1, lift=False):
    ov, ot = box(0.0, 0.0, 0.04, 0.04, 0.04, 0.04)
    pts = []
    for i in range(40):
        for j in range(40):
            pts += [-0.04 + 0.002 * i, -0.04 + 0.002 * j, 0.08]
    hv, ht = box(0.07, 0.0, 0.06, 0.02, 0.05, 0.01)
    fv, ft = box(0.05, 0.0, 0.1, 0.005, 0.005, 0.03)
    hv2, ht2 = hv + fv, ht + [k + 8 for k in ft]
    links = [0] * 12 + [1] * 12
    return {"format_version": 1, "object": obj, "placement": placement, "seed": seed, "planner": "inference",
            "camera": {"position": [0.5, 0.29, 0.42], "target": [0.0, 0.0, 0.04], "fov_y_deg": 45, "width": 320,
                       "height": 240},
            "cloud": {"points_total": 1600, "points": pts},
            "object_mesh": {"world_T_object": [0, 0, 0, 1, 0, 0, 0], "vertices": ov, "triangles": ot},
            "grasp": {"type": "rim", "example": 1, "likelihood": 101.5, "world_T_wrist": [0.1, 0, 0.1, 1, 0, 0, 0],
                      "configuration": [0.0] * 19,
                      "hand_mesh": {"vertices": hv2, "triangles": ht2, "triangle_link": links}},
            "simulated": {"state": "equilibrium", "world_T_wrist": [0.1, 0, 0.1, 1, 0, 0, 0],
                          "configuration": [0.1] * 19,
                          "world_T_object": [0.01, 0, 0, math.cos(0.1), 0, 0, math.sin(0.1)],
                          "hand_mesh": {"vertices": hv2, "triangles": ht2, "triangle_link": links}},
            "verdict": {"success_lift": lift, "success_strict": False, "displacement_m": 0.2, "rotation_deg": 3.0,
                        "reason": "moved 20.0 cm during the hold"},
            "link_names": ["palm", "index_distal_link"]}


def write(path, **kw):
    with open(path, "w") as f:
        json.dump(scene(**kw), f)
