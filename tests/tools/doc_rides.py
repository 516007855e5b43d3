#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Rewrites docs/RESULTS.md's ride table, the prose pairs that quote it and the rider sweep table
from the binary given (argv[1]), run from the top of the tree: `python3 tests/tools/doc_rides.py build/amlfc`.
Run it after a change that moves ride results on purpose; tests/python/test_doc_figures.py checks them."""
import json, re, subprocess, sys, tempfile, os, shlex
A = sys.argv[1]
p = "docs/RESULTS.md"
text = open(p, encoding="utf-8").read()
start = text.index("## Riding at speed")
end = text.find("\n## ", start + 5)
sec = text[start:end]
lines = sec.split("\n")
scenario = None
vals = {}
def fmt_wh(v):
    if v is None: return ""
    return f"{v:.0f}" if v >= 100 else f"{v:.1f}"
for i, line in enumerate(lines):
    if not line.startswith("|"): continue
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) != 10 or cells[0] in ("scenario", "---") or cells[1] == "every controller": continue
    scenario = cells[0] or scenario
    if not re.fullmatch(r"[0-9.]+", cells[4] or "x"): continue
    out = subprocess.run([A, "run", "--scenario", "ride/" + scenario, "--controller", cells[1], "--json"],
                         capture_output=True, text=True, check=True).stdout
    d = json.loads(out)
    fell = "no" if not d["fell"] else f"FELL {d['fall_cause']}"
    new = [cells[0], cells[1], fell, f"{d['max_speed_kmh']:.1f}", f"{d['pitch_rmse_deg']:.3f}",
           f"{d['peak_duty']:.3f}", f"{d['duty_saturated_s']:.2f}", f"{d['peak_current_a']:.0f}",
           fmt_wh(d["wh_per_km"]) if not d["fell"] else "", f"{d['pushback_s']:.1f}"]
    vals[(scenario, cells[1])] = float(new[4])
    lines[i] = "| " + " | ".join(new) + " |"
sec = "\n".join(lines)
# The prose pairs "NAME a against b" of the AMLFC-below-fuzzy sentence.
names = {"cruise": "cruise_25kmh", "hill": "hill_10pct", "headwind": "headwind", "bump": "bump_at_speed",
         "low battery": "low_battery"}
m = re.search(r"(AMLFC's pitch RMSE is below the fixed fuzzy controller's in every ride it rides\*\* \()(.*?)(\)\.)", sec, re.S)
def pair(mm):
    name = " ".join(mm.group(1).split()).strip(", ")
    s = names[name]
    return f"{mm.group(1)}{mm.group(2)}{vals[(s, 'amlfc')]:.3f}{mm.group(4)}against{mm.group(6)}{vals[(s, 'fuzzy')]:.3f}"
body = re.sub(r"([a-z]+(?: battery)?)(\s+)([0-9.]+)(\s+)(against)(\s+)([0-9.]+)", lambda mm: (lambda name: f"{mm.group(1)}{mm.group(2)}{vals[(names[name], 'amlfc')]:.3f}{mm.group(4)}against{mm.group(6)}{vals[(names[name], 'fuzzy')]:.3f}")(" ".join(mm.group(1).split())), m.group(2))
sec = sec[:m.start(2)] + body + sec[m.end(2):]
# The rider sweep.
cmd = re.search(r"`amlfc (sweep --scenario .*?)`", sec.split("### The rider at speed", 1)[1].split("\n", 1)[1], re.S).group(1).replace("\n", " ")
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "s.jsonl")
    subprocess.run([A, *shlex.split(cmd), "--threads", "2", "--out", out], check=True, capture_output=True)
    got = json.loads(subprocess.run([A, "sweep", "summary", "--json", out], capture_output=True, text=True, check=True).stdout)["controllers"]
lines = sec.split("\n")
for i, l in enumerate(lines):
    cells = [c.strip() for c in l.strip().strip("|").split("|")]
    if l.startswith("|") and len(cells) == 6 and cells[0] in got:
        c = got[cells[0]]; r = c["rmse_deg"]
        lines[i] = f"| {cells[0]} | {c['falls']}/{c['runs']} | {r['p5']:.3f} | {r['p50']:.3f} | {r['p95']:.3f} | {r['max']:.3f} |"
sec = "\n".join(lines)
open(p, "w", encoding="utf-8").write(text[:start] + sec + text[end:])
print("rides regenerated:", len(vals), "rows")
