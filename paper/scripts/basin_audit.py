"""Reading and scoring `basin reproduce --audit K` files (OUT/audit.csv), shared by audit-rules
(which documents the rules) and make-report (which reads the shipped dev audits). Pure functions
of the files: BadInput names the file and the value that is wrong."""
import csv
import math
import os

from basin_stats import sign_test_p, wilson

COLUMNS = ("object", "placement", "rank", "executed", "grasp_type", "likelihood", "proxy_made", "proxy_lift",
           "proxy_held", "proxy_displacement_m", "proxy_rotation_deg", "object_lift", "object_held")
RULES = ("rank1", "first-lift", "margin", "first-held")
MAX_DISPLACEMENT_M, MAX_ROTATION_DEG = 0.05, 15.0


class BadInput(Exception):
    pass


def audit_path(path):
    return os.path.join(path, "audit.csv") if os.path.isdir(path) else path


def flag(path, line, column, text):
    if text not in ("0", "1"):
        raise BadInput(f"{path}:{line}: {column} must be 0 or 1, got '{text}'")
    return int(text)


def number(path, line, column, text, kind=float, empty_ok=False):
    if empty_ok and text == "":
        return math.nan
    try:
        v = kind(text)
    except ValueError:
        raise BadInput(f"{path}:{line}: {column} is not a number: '{text}'")
    if kind is float and not math.isfinite(v):
        raise BadInput(f"{path}:{line}: {column} is not finite: '{text}'")
    return v


def read_audit(path, tag):
    """{(tag, object, placement): [candidate by rank]}; BadInput names the file and value."""
    path = audit_path(path)
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
            header = rows[0].keys() if rows else None
    except OSError as e:
        raise BadInput(f"{path}: cannot read: {e.strerror}")
    except (csv.Error, UnicodeDecodeError) as e:
        raise BadInput(f"{path}: not a CSV file: {e}")
    if not rows:
        raise BadInput(f"{path}: no candidates (an empty file or a header only)")
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise BadInput(f"{path}: not an audit.csv: no column '{missing[0]}'")
    trials = {}
    for i, r in enumerate(rows, start=2):
        if not r["object"]:
            raise BadInput(f"{path}:{i}: empty object name")
        key = (tag, r["object"], number(path, i, "placement", r["placement"], int))
        c = {"rank": number(path, i, "rank", r["rank"], int), "type": r["grasp_type"],
             "executed": flag(path, i, "executed", r["executed"])}
        for col in ("proxy_made", "proxy_lift", "proxy_held", "object_lift", "object_held"):
            c[col] = flag(path, i, col, r[col])
        c["margin"] = max(number(path, i, "proxy_displacement_m", r["proxy_displacement_m"], empty_ok=True) /
                          MAX_DISPLACEMENT_M,
                          number(path, i, "proxy_rotation_deg", r["proxy_rotation_deg"], empty_ok=True) /
                          MAX_ROTATION_DEG)
        if c["proxy_lift"] and math.isnan(c["margin"]):
            raise BadInput(f"{path}:{i}: proxy_lift is 1 but its displacement or rotation is empty")
        cands = trials.setdefault(key, [])
        if (not cands and c["rank"] != 0) or (cands and c["rank"] <= cands[-1]["rank"]):
            expected = "rank 0" if not cands else f"a rank above {cands[-1]['rank']}"
            raise BadInput(f"{path}:{i}: {r['object']} placement {key[2]}: rank {c['rank']} where {expected} was "
                           f"expected (rows must be in rank order, from 0)")
        cands.append(c)
    return path, trials


def choose(rule, cands):
    """The candidate (its position in the trial's rows) a rule picks."""
    if rule == "rank1":
        return 0
    if rule == "first-lift":
        return next((i for i, c in enumerate(cands) if c["proxy_lift"]), 0)
    if rule == "first-held":
        return next((i for i, c in enumerate(cands) if c["proxy_held"]), 0)
    if rule == "margin":
        lifting = [i for i, c in enumerate(cands) if c["proxy_lift"]]
        return min(lifting, key=lambda i: (cands[i]["margin"], i)) if lifting else 0
    raise ValueError(rule)


def auc_pairs(cands):
    """(wins, pairs) of the within-trial AUC: pairs of one lifting and one failing candidate."""
    wins, pairs = 0.0, 0
    for a in cands:
        for b in cands:
            if a["object_lift"] and not b["object_lift"]:
                pairs += 1
                wins += 1.0 if a["proxy_lift"] > b["proxy_lift"] else 0.5 if a["proxy_lift"] == b["proxy_lift"] else 0.0
    return wins, pairs


def score(trials, baseline):
    n = len(trials)
    picks = {rule: {k: choose(rule, c) for k, c in trials.items()} for rule in RULES}
    out = {"trials": n, "candidates": sum(len(c) for c in trials.values()), "rules": {}}
    for rule in RULES:
        lifts = sum(trials[k][picks[rule][k]]["object_lift"] for k in trials)
        lo, hi = wilson(lifts, n)
        entry = {"lift": lifts, "rate": lifts / n, "wilson95": [lo, hi]}
        if rule != baseline:
            gained = sorted(k for k in trials if trials[k][picks[rule][k]]["object_lift"] >
                            trials[k][picks[baseline][k]]["object_lift"])
            lost = sorted(k for k in trials if trials[k][picks[rule][k]]["object_lift"] <
                          trials[k][picks[baseline][k]]["object_lift"])
            entry.update({"gained": len(gained), "lost": len(lost), "sign_test_p": sign_test_p(len(gained), len(lost)),
                          "other_choice": sum(1 for k in trials if picks[rule][k] != picks[baseline][k]),
                          "gained_trials": [list(k) for k in gained], "lost_trials": [list(k) for k in lost]})
        out["rules"][rule] = entry
    oracle = sum(1 for c in trials.values() if any(x["object_lift"] for x in c))
    out["oracle"] = {"lift": oracle, "rate": oracle / n}
    made = [x for c in trials.values() for x in c if x["proxy_made"]]
    agree = sum(1 for x in made if x["proxy_lift"] == x["object_lift"])
    wins = pairs = 0
    for c in trials.values():
        w, p = auc_pairs([x for x in c if x["proxy_made"]])
        wins, pairs = wins + w, pairs + p
    out["proxy"] = {"candidates": len(made), "agreement": agree / len(made) if made else None,
                    "auc_within_trial": wins / pairs if pairs else None, "auc_pairs": pairs}
    executed = {k: next((i for i, x in enumerate(c) if x["executed"]), None) for k, c in trials.items()}
    out["executed_is_first_lift"] = all(executed[k] == picks["first-lift"][k] for k in trials)
    return out
