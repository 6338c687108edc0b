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
  out/summary.csv, summary.md     the checks (verdicts.py): each engine's bed holds below
                                  Terzaghi's (G_s - 1)(1 - n) at its initial porosity and fails at
                                  the first step at or above it; both engines fail at the same
                                  step; the paper's figures beside ours, reported (its column is
                                  another), with the side-by-side table and the run times
  out/seepage.png                 discharge and heave against the gradient, both engines
and exits 1 when a check fails. Seed 003 reports i_c = 1.47 (its experiment 1.16), heave 5.1% at
i = 1.26, K about 0.0068 m/s and a coordination number falling from about 9.4 to 4.1 at i_c.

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

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from verdicts import Check, plotting, read_csv, write_summary  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCENE = os.path.join(ROOT, "examples", "upward_seepage_column.toml")
QUICKSAND = os.environ.get("QUICKSAND", os.path.join(ROOT, "build", "quicksand"))
OUT = os.path.join(HERE, "out")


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

    table = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    table += ["| " + " | ".join(fmt(v) for v in row) + " |" for row in rows]
    notes = ["## The steps side by side", ""] + table + ["",
             "settled: 1 came to rest with a steady discharge, 0 held to hold_max, 2 failed (heave above the limit)", ""]

    # Terzaghi (seed 002 eq. 15; physics.md): i_c = (G_s - 1)(1 - n), G_s = 2.65 the scene's sand.
    terzaghi_source = "Terzaghi i_c = (G_s - 1)(1 - n) at the engine's initial porosity (seed 002 eq. 15, physics.md)"
    checks = []
    failed_step = {}
    for e, s in steps.items():
        n0 = s[0]["porosity"]
        i_terzaghi = 1.65 * (1 - n0)
        failed = [r for r in s if r["failed"]]
        held = [r for r in s if not r["failed"]]
        if held:
            checks.append(Check(f"{e}: last step held, gradient", held[-1]["gradient"], i_terzaghi, terzaghi_source, "at most"))
        if failed:
            failed_step[e] = int(failed[0]["step"])
            checks.append(Check(f"{e}: first step failed, gradient", failed[0]["gradient"], i_terzaghi, terzaghi_source, "at least"))
        else:
            checks.append(Check(f"{e}: the bed failed within the protocol", 0.0, 1.0, "the protocol's steps pass Terzaghi's i_c", "absolute"))
        # The paper's column: 16 mm wide, 12,309 spheres, its own packing; ours is another.
        checks.append(Check(f"{e}: critical gradient against the paper's", failed[0]["gradient"] if failed else float("nan"), 1.47,
                            "seed 003 (LIGGGHTS + OpenFOAM): not at matched settings (its column is 16 mm wide and packed by "
                            "its own settling), reported", "reported"))
        darcy = [r for r in held if r["settled"]]
        if darcy:
            conductivity = sum(r["discharge_velocity"] / r["gradient"] for r in darcy) / len(darcy)
            checks.append(Check(f"{e}: hydraulic conductivity K over the settled steps", conductivity, 0.0068,
                                "seed 003's K; its sand and packing are another column's, reported", "reported", unit="m/s"))
        notes.append(f"- {e}: Terzaghi's i_c = {i_terzaghi:.3g} at n = {n0:.4f}; run {seconds(e):.0f} s; {summary_line(e)}")
    if len(failed_step) == 2:
        checks.append(Check("tfm fails at the step CFD-DEM fails at (step index)", float(failed_step["tfm"]), float(failed_step["cfd-dem"]),
                            "the CFD-DEM run of the same scene", "absolute", 0.0))
    if "cfd-dem" in steps and "tfm" in steps:
        both = [(a, b) for a, b in zip(steps["cfd-dem"], steps["tfm"]) if not a["failed"] and not b["failed"]]
        if both:
            worst = max(abs(b["discharge_velocity"] / a["discharge_velocity"] - 1) for a, b in both)
            checks.append(Check("tfm discharge against CFD-DEM's, largest relative difference over the held steps", worst, 0.0,
                                "the CFD-DEM run; the engines' beds start at other porosities and their drags are averaged "
                                "differently, reported", "reported"))
        dem = steps["cfd-dem"]
        checks.append(Check("cfd-dem: coordination number at the first step", dem[0]["coordination_number"], 9.4,
                            "seed 003's initial coordination number; our settling stops at a looser contact network, reported",
                            "reported"))

    pyplot = plotting()
    if pyplot is not None:
        figure, (left, right) = pyplot.subplots(1, 2, figsize=(10, 4))
        for e, s in steps.items():
            gradient = [r["gradient"] for r in s]
            left.plot(gradient, [r["discharge_velocity"] for r in s], "o-", label=e)
            right.plot(gradient, [100 * r["heave"] for r in s], "o-", label=e)
            for axis in (left, right):
                axis.axvline(1.65 * (1 - s[0]["porosity"]), linestyle=":", color="grey")
        left.set_xlabel("hydraulic gradient i")
        left.set_ylabel("discharge velocity [m/s]")
        right.set_xlabel("hydraulic gradient i")
        right.set_ylabel("heave [%]")
        right.set_yscale("log")
        left.legend()
        right.set_title("dotted: Terzaghi's i_c at each initial porosity", fontsize=9)
        figure.tight_layout()
        figure.savefig(os.path.join(OUT, "seepage.png"), dpi=120)
    return write_summary(OUT, "Upward seepage to fluidization (seed 003), both engines", checks, notes)


if __name__ == "__main__":
    sys.exit(main())
