#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Measures AMLFC against the ride targets (docs/CONTROLLER.md#the-ride-targets) and prints the table.

    python3 tests/tools/ride_targets.py build/amlfc [--law robust|paper|default] [--set KEY=VALUE ...]

Every ride of scenarios/ride/ runs at 200 Hz and at 1 kHz (scenario.control_period_s=0.001) with
the model-free controllers (amlfc, fuzzy, pid, afsmc, pid-tuned) and the LQG (at 200 Hz only: its
design does not converge at 1 kHz, so its Wh/km is the 200 Hz one at both rates), one seed. Then
the paper's scenarios with 8 seeds (the paper's claim and AMLFC's mean RMSE against the paper
law's) and the rider sweep on the hill. The law's options are given as --set controller.KEY=VALUE
and apply to AMLFC only; --law default sets nothing, so after the default flips the table is the
default's. The targets, per ride and rate:

- AMLFC does not fall; its current ripple <= 8 A; peak winding <= 90 C; Wh/km <= 1.25x the LQG's;
- its pitch RMSE is the lowest of the model-free controllers that did not fall, or within 10 %;
- the paper's five scenarios: AMLFC best of pid, fuzzy, afsmc; its 8-seed mean RMSE <= 1.1x the
  paper law's on balance, nonzero_initial and move_forward;
- the rider sweep on the hill: no falls, ripple p95 <= 10 A.

The rough road's ripple target is checked against the road's own: ripple <= 8 A or <= the LQG's
(docs/CONTROLLER.md says why). A ride on which every controller, the LQG too, falls (the rider who
ignores the pushback) has no target. Prints markdown; exit 0 whatever the verdicts.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

MODEL_FREE = ["amlfc", "fuzzy", "pid", "afsmc", "pid-tuned"]
RATES = [("200 Hz", []), ("1 kHz", ["scenario.control_period_s=0.001"])]
PAPER = ["balance", "nonzero_initial", "move_forward"]
RIPPLE_MAX_A = 8.0
TEMP_MAX_C = 90.0
WH_RATIO_MAX = 1.25
RMSE_SLACK = 1.10
SWEEP_RIPPLE_P95_MAX_A = 10.0


def rides(root):
    d = os.path.join(root, "scenarios", "ride")
    return sorted(f[:-5] for f in os.listdir(d) if f.endswith(".toml"))


def compare(exe, scenarios, controllers, sets, seeds=1):
    cmd = [exe, "compare", "--scenarios", ",".join(scenarios), "--controllers", ",".join(controllers), "--json"]
    if seeds > 1:
        cmd += ["--seeds", str(seeds)]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"ride_targets: {' '.join(cmd)}: {p.stderr.strip()}")
    return json.loads(p.stdout)["scenarios"]


def law_sets(law, extra):
    if law == "default":
        return list(extra)
    return [f"controller.law={law}"] + list(extra)


def fmt_cell(m):
    if m is None:
        return "-"
    if m.get("fell"):
        return f"**fell** ({m.get('fall_cause') or 'fell'})"
    t = m.get("peak_motor_temp_c")
    t = "-" if t is None else f"{t:.0f} °C"
    wh = m.get("wh_per_km")
    wh = "-" if wh is None else f"{wh:.1f}"
    return f"{m['current_ripple_a']:.1f} A, {t}, {wh}, {m['pitch_rmse_deg']:.3f}°"


def verdicts(name, ms, lqg):
    a = ms["amlfc"]
    out = {}
    out["no fall"] = not a.get("fell")
    if a.get("fell"):
        return out, "fell"
    road = lqg["current_ripple_a"] if lqg else 0.0
    rip_ok = a["current_ripple_a"] <= RIPPLE_MAX_A or (name == "rough_road" and a["current_ripple_a"] <= road)
    out["ripple"] = rip_ok
    t = a.get("peak_motor_temp_c")
    out["winding"] = t is None or t <= TEMP_MAX_C
    if lqg and lqg.get("wh_per_km") is not None and a.get("wh_per_km") is not None and not lqg.get("fell"):
        lw, aw = lqg["wh_per_km"], a["wh_per_km"]
        out["Wh/km"] = aw <= WH_RATIO_MAX * lw if lw > 0 else aw <= lw / WH_RATIO_MAX
    best = min(m["pitch_rmse_deg"] for c, m in ms.items() if c in MODEL_FREE and not m.get("fell"))
    out["RMSE"] = a["pitch_rmse_deg"] <= RMSE_SLACK * best
    return out, f"best {best:.3f}°"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("binary")
    ap.add_argument("--law", default="robust", choices=["robust", "paper", "default"])
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE for every run (AMLFC's law options)")
    ap.add_argument("--rides", default="", help="comma-separated ride names (default: every ride)")
    ap.add_argument("--no-paper", action="store_true", help="skip the paper's scenarios")
    ap.add_argument("--no-sweep", action="store_true", help="skip the rider sweep")
    a = ap.parse_args()
    exe = os.path.abspath(a.binary)
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    names = a.rides.split(",") if a.rides else rides(root)
    sets = law_sets(a.law, a.set)
    scen = [f"ride/{n}" for n in names]

    lqg = compare(exe, scen, ["lqg"], sets)
    res = {}
    for rate, extra in RATES:
        res[rate] = compare(exe, scen, MODEL_FREE, sets + extra)

    print(f"Options: `{' '.join('--set ' + s for s in sets) or '(defaults)'}`; one seed per ride.")
    print("Each cell: current ripple, peak winding, Wh/km, pitch RMSE (- where the vehicle has no thermal model).")
    print("The LQG runs at 200 Hz only (its design does not converge at 1 kHz); its Wh/km is the bar at both rates.\n")
    print("| ride @ rate | " + " | ".join(MODEL_FREE) + " | lqg (200 Hz) | AMLFC verdict |")
    print("|---|" + "---|" * (len(MODEL_FREE) + 2))
    misses = []
    for n in names:
        l = lqg[f"ride/{n}"]["lqg"]
        for rate, _ in RATES:
            ms = res[rate][f"ride/{n}"]
            if l.get("fell") and all(m.get("fell") for m in ms.values()):
                # the ride ends in a fall whoever rides (the rider ignores the pushback): no target
                cells = " | ".join(fmt_cell(ms.get(c)) for c in MODEL_FREE)
                print(f"| {n} @ {rate} | {cells} | {fmt_cell(l)} | every controller falls: the ride's end |")
                continue
            v, note = verdicts(n, ms, l)
            bad = [k for k, ok in v.items() if not ok]
            if bad:
                misses.append(f"{n} @ {rate}: {', '.join(bad)}")
            verdict = "all met" if not bad else "misses " + ", ".join(bad)
            cells = " | ".join(fmt_cell(ms.get(c)) for c in MODEL_FREE)
            print(f"| {n} @ {rate} | {cells} | {fmt_cell(l)} | {verdict} ({note}) |")
    print()

    if not a.no_paper:
        cur = compare(exe, PAPER + ["parameter_uncertainty", "robustness"], ["amlfc", "pid", "fuzzy", "afsmc"], sets, seeds=8)
        ref = compare(exe, PAPER, ["amlfc"], [s for s in a.set if not s.startswith("controller.")] + ["controller.law=paper"], seeds=8)
        print("Paper scenarios, 8 seeds, mean RMSE [deg]:\n")
        print("| scenario | amlfc | paper law | ratio | pid | fuzzy | afsmc | claim |")
        print("|---|---|---|---|---|---|---|---|")
        for s, cs in cur.items():
            am = cs["amlfc"]["rmse_deg"]
            others = {c: cs[c]["rmse_deg"] for c in ["pid", "fuzzy", "afsmc"]}
            claim = all(am < o or cs[c].get("fell") for c, o in others.items()) and not cs["amlfc"].get("fell")
            if s in ref:
                p = ref[s]["amlfc"]["rmse_deg"]
                ratio = am / p
                rs = f"{p:.4f} | {ratio:.3f}{'' if ratio <= RMSE_SLACK else ' **miss**'}"
                if ratio > RMSE_SLACK:
                    misses.append(f"paper {s}: {ratio:.3f}x the paper law")
            else:
                rs = "- | -"
            if not claim:
                misses.append(f"paper {s}: claim fails")
            print(f"| {s} | {am:.4f} | {rs} | {others['pid']:.4f} | {others['fuzzy']:.4f} | {others['afsmc']:.4f} | "
                  f"{'holds' if claim else '**fails**'} |")
        print()

    if not a.no_sweep:
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "sweep.jsonl")
            cmd = [exe, "sweep", "--scenario", "ride/hill_10pct", "--controllers", "amlfc",
                   "--vary", "vehicle.rider_mass_kg=50:150:5", "--vary", "vehicle.rider_com_height_m=0.8:1.2:5",
                   "--threads", "2", "--out", out]
            for s in sets:
                cmd += ["--set", s]
            p = subprocess.run(cmd, capture_output=True, text=True)
            if p.returncode != 0:
                sys.exit(f"ride_targets: {' '.join(cmd)}: {p.stderr.strip()}")
            rows = [json.loads(x) for x in open(out)][1:]
        rip, falls = [], 0
        for r in rows:
            m = r["results"]["amlfc"] if "results" in r else r["amlfc"]
            falls += bool(m["fell"])
            rip.append(m["current_ripple_a"])
        rip.sort()
        p95 = rip[min(len(rip) - 1, int(0.95 * (len(rip) - 1) + 0.5))]
        ok = falls == 0 and p95 <= SWEEP_RIPPLE_P95_MAX_A
        if not ok:
            misses.append(f"rider sweep: {falls} falls, ripple p95 {p95:.1f} A")
        print(f"Rider sweep on ride/hill_10pct (rider_mass_kg 50:150:5 x rider_com_height_m 0.8:1.2:5, {len(rows)} "
              f"rows): {falls} falls, ripple p95 {p95:.1f} A, max {rip[-1]:.1f} A: {'met' if ok else '**miss**'}.\n")

    print("Misses: " + ("; ".join(misses) if misses else "none") + ".")


if __name__ == "__main__":
    main()
