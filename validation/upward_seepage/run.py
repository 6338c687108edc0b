#!/usr/bin/env python3
"""Upward seepage to fluidization (seed 003) in both engines, side by side.

Runs examples/upward_seepage_column.toml (or --scene) with its stepped-pressure protocol as
CFD-DEM and as the two-fluid model (--model tfm), from the same file, and writes
  out/cfd-dem/, out/tfm/          the two runs (CFD-DEM's packing.txt is kept and reused)
  out/side_by_side.csv            one row per pressure step: gradient, discharge velocity,
                                  porosity and heave of each engine, and CFD-DEM's coordination
                                  number and kinetic energies at the end of the step
  out/summary.md                  the same as a table, the critical gradient of each (the
                                  gradient of the step at which the heave passed
                                  protocol.failure_heave), Terzaghi's (G_s - 1)(1 - n) at each
                                  engine's initial porosity, and the run time of each
Seed 003 reports i_c = 1.47 (its experiment 1.16), heave 5.1% at i = 1.26 and a coordination
number falling from about 9.4 to 4.1 at i_c.

Usage:
  python3 validation/upward_seepage/run.py [--scene FILE] [--engines cfd-dem,tfm] [--no-run]
QUICKSAND=path runs another build; --no-run only summarises the runs already in out/.
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCENE = os.path.join(ROOT, "examples", "upward_seepage_column.toml")
QUICKSAND = os.environ.get("QUICKSAND", os.path.join(ROOT, "build", "quicksand"))
OUT = os.path.join(HERE, "out")


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    names = [re.sub(r" \[.*\]$", "", h) for h in rows[0]]
    return [dict(zip(names, map(float, r))) for r in rows[1:]]


def run(engine, scene_file):
    directory = os.path.join(OUT, engine)
    text = open(scene_file).read()
    text = re.sub(r'\ndirectory = "[^"]*"', f'\ndirectory = "{directory}"', text)
    scene = os.path.join(OUT, f"scene_{engine}.toml")
    os.makedirs(OUT, exist_ok=True)
    with open(scene, "w") as f:
        f.write(text)
    command = [QUICKSAND, "run", scene, "--model", engine, "--overwrite"]
    print("running:", " ".join(command), flush=True)
    started = time.time()
    result = subprocess.run(command, capture_output=True, text=True)
    elapsed = time.time() - started
    with open(os.path.join(OUT, f"{engine}.log"), "w") as f:
        f.write(result.stdout + result.stderr)
    if result.returncode != 0:
        sys.exit(f"{engine} run failed ({result.returncode}):\n{result.stderr}")
    with open(os.path.join(OUT, f"{engine}.seconds"), "w") as f:
        f.write(f"{elapsed:.1f}\n")


def summary_line(engine):
    path = os.path.join(OUT, f"{engine}.log")
    lines = [l for l in open(path) if l.startswith("summary:")] if os.path.exists(path) else []
    return lines[-1].strip() if lines else ""


def seconds(engine):
    path = os.path.join(OUT, f"{engine}.seconds")
    return float(open(path).read()) if os.path.exists(path) else float("nan")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--scene", default=SCENE)
    parser.add_argument("--engines", default="cfd-dem,tfm")
    parser.add_argument("--no-run", action="store_true")
    args = parser.parse_args()
    engines = args.engines.split(",")
    if not args.no_run:
        for engine in engines:
            run(engine, args.scene)

    steps = {e: read_csv(os.path.join(OUT, e, "protocol.csv")) for e in engines if os.path.exists(os.path.join(OUT, e, "protocol.csv"))}
    start = {}
    for e in steps:
        dem = os.path.join(OUT, e, "dem.csv")
        if os.path.exists(dem):
            start[e] = read_csv(dem)[0]["porosity"]
    count = max(len(s) for s in steps.values())
    columns = ["step", "pressure [Pa]"]
    for e in steps:
        columns += [f"{e} gradient", f"{e} discharge [m/s]", f"{e} porosity", f"{e} heave", f"{e} settled"]
    if "cfd-dem" in steps:
        columns += ["cfd-dem coordination", "cfd-dem KE translational [J]", "cfd-dem KE rotational [J]"]
    rows = []
    for k in range(count):
        row = [k, next(s[k]["pressure"] for s in steps.values() if k < len(s))]
        for e, s in steps.items():
            r = s[k] if k < len(s) else None
            row += [r["gradient"], r["discharge_velocity"], r["porosity"], r["heave"], int(r["settled"]) + 2 * int(r["failed"])] if r else [""] * 5
        if "cfd-dem" in steps:
            r = steps["cfd-dem"][k] if k < len(steps["cfd-dem"]) else None
            row += [r["coordination_number"], r["kinetic_energy_translational"], r["kinetic_energy_rotational"]] if r else [""] * 3
        rows.append(row)
    with open(os.path.join(OUT, "side_by_side.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(columns)
        writer.writerows(rows)

    def fmt(v):
        return v if isinstance(v, str) else (f"{v:.4g}" if isinstance(v, float) else str(v))

    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(fmt(v) for v in row) + " |" for row in rows]
    lines.append("")
    lines.append("settled: 1 came to rest with a steady discharge, 0 held to hold_max, 2 failed (heave above the limit)")
    lines.append("")
    for e, s in steps.items():
        failed = [r for r in s if r["failed"]]
        critical = f"{failed[0]['gradient']:.3g} (the bed failed at {failed[0]['pressure']:g} Pa)" if failed else "not reached"
        last_held = [r for r in s if not r["failed"]]
        below = f", last step held at i = {last_held[-1]['gradient']:.3g}" if last_held else ""
        n0 = s[0]["porosity"]
        lines.append(f"- {e}: critical gradient {critical}{below}; Terzaghi (G_s - 1)(1 - n) = {1.65 * (1 - n0):.3g} at n = {n0:.3f}; "
                     f"run {seconds(e):.0f} s")
        lines.append(f"  - {summary_line(e)}")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(OUT, "summary.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
