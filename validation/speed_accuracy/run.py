#!/usr/bin/env python3
"""The speed-accuracy trade on the leaking pipe at 27 kPa (seed 001): what a cheaper run costs.

Runs the pipe's first END seconds in variants of mesh, time step and convection scheme, two at a
time on two cores, and measures each against the reference run (the paper's columns, 0.155 mm at
the slot, with the coarse example's rows, 0.73 mm at the slot: fine in both directions where the
jet starts; dt_max 1e-3 s, superbee) in the quantities seed 001 reports:
  slot flow       the fluid volume flow through the slot at END (monitor_slot_flow.csv);
  excess pressure the centreline profile at END, its largest difference over the reference's peak;
  porosity        the centreline profile at END, its largest difference (absolute).
Writes out/speed_accuracy.csv and .md (variant, cells, wall s, the three errors) and
out/speed_accuracy.png (each error against wall time), and exits 1 when a run fails. The errors
are reported, not judged: they are what the README's advice on settings rests on.

Usage: python3 validation/speed_accuracy/run.py [--end T] [--no-run]
About 2 minutes on two cores at the default END = 0.05 s, 4 at 0.1 s.
"""
import argparse
import concurrent.futures
import csv
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
QUICKSAND = os.environ.get("QUICKSAND", os.path.join(ROOT, "build", "quicksand"))
OUT = os.path.join(HERE, "out")
sys.path.insert(0, os.path.dirname(HERE))
from verdicts import plotting  # noqa: E402

PAPER = os.path.join(ROOT, "examples", "leaking_pipe_2d.toml")
COARSE = os.path.join(ROOT, "examples", "leaking_pipe_2d_coarse.toml")
# The rows of the two examples: the coarse one's graded from 0.73 mm at the slot, the paper's 5 mm.
GRADED_ROWS = "[mesh.y]\nzones = [\n  { length = 0.05, cells = 20, grading = 8.0 },\n  { length = 0.25, cells = 25 },\n]\n"
UNIFORM_ROWS = "[mesh.y]\nzones = [{ length = 0.3, cells = 60 }]\n"
# name, scene, {key: value} replaced in the scene text ("key = ..." lines; "[mesh.y]" the table)
VARIANTS = [
    ("fine columns and rows at the slot (reference)", PAPER, {"[mesh.y]": GRADED_ROWS}),
    ("paper's mesh (5 mm rows)", PAPER, {}),
    ("coarse mesh", COARSE, {}),
    ("coarse columns, 5 mm rows", COARSE, {"[mesh.y]": UNIFORM_ROWS}),
    ("coarse, dt_max 3e-4 s", COARSE, {"dt_max": "3.0e-4"}),
    ("coarse, dt_max 3e-3 s", COARSE, {"dt_max": "3.0e-3"}),
    ("coarse, upwind", COARSE, {"convection": '"upwind"'}),
]


def scene_text(scene, changes, directory):
    text = open(scene).read()
    text = re.sub(r'\ndirectory = "[^"]*"', f'\ndirectory = "{directory}"', text)
    for key, value in changes.items():
        if key.startswith("["):  # a whole table
            text, count = re.subn(r"\[mesh\.y\]\nzones = (\[[^\n]*\]\n|\[\n.*?\n\]\n)", lambda m: value, text, count=1, flags=re.S)
        else:
            text, count = re.subn(rf"\n{key} = [^\n#]*", f"\n{key} = {value} ", text, count=1)
        if count != 1:
            sys.exit(f"speed_accuracy: {scene} has no {key} to change")
    return text


def run(index, end):
    name, scene, changes = VARIANTS[index]
    directory = os.path.join(OUT, f"variant_{index}")
    path = os.path.join(OUT, f"variant_{index}.toml")
    with open(path, "w") as f:
        f.write(scene_text(scene, changes, directory))
    started = time.time()
    result = subprocess.run([QUICKSAND, "run", path, "--end", str(end), "--overwrite", "--quiet"], capture_output=True, text=True)
    seconds = time.time() - started
    with open(os.path.join(OUT, f"variant_{index}.log"), "w") as f:
        f.write(result.stdout + result.stderr)
    with open(os.path.join(OUT, f"variant_{index}.seconds"), "w") as f:
        f.write(f"{seconds:.2f}\n")
    return name, result.returncode


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return [list(map(float, r)) for r in rows[1:] if r]


def last_profile(path):
    rows = read_csv(path)
    t = rows[-1][0]
    return t, [r[-1] for r in rows if r[0] == t]


def cells(index):
    log = open(os.path.join(OUT, f"variant_{index}.log")).read()
    found = re.search(r"summary: (\d+) cells", log)
    return int(found.group(1)) if found else 0


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--end", type=float, default=0.05)
    parser.add_argument("--no-run", action="store_true")
    args = parser.parse_args()
    os.makedirs(OUT, exist_ok=True)
    if not args.no_run:
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            for name, code in pool.map(lambda i: run(i, args.end), range(len(VARIANTS))):
                print(f"{name}: exit {code}", flush=True)
                if code != 0:
                    sys.exit(f"speed_accuracy: the run '{name}' failed; see {OUT}")

    def outputs(index):
        d = os.path.join(OUT, f"variant_{index}")
        flow = read_csv(os.path.join(d, "monitor_slot_flow.csv"))[-1][2]
        _, pressure = last_profile(os.path.join(d, "probe_centreline_p_excess.csv"))
        _, porosity = last_profile(os.path.join(d, "probe_centreline_eps_f.csv"))
        seconds = float(open(os.path.join(OUT, f"variant_{index}.seconds")).read())
        return flow, pressure, porosity, seconds

    reference_flow, reference_p, reference_n, _ = outputs(0)
    peak = max(abs(v) for v in reference_p)
    rows = []
    for index, (name, _, _) in enumerate(VARIANTS):
        flow, pressure, porosity, seconds = outputs(index)
        rows.append((name, cells(index), seconds, (flow - reference_flow) / abs(reference_flow),
                     max(abs(a - b) for a, b in zip(pressure, reference_p)) / peak, max(abs(a - b) for a, b in zip(porosity, reference_n))))
    with open(os.path.join(OUT, "speed_accuracy.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["variant", "cells", "wall [s]", "slot flow error [-]", "centreline p_excess error [-]", "centreline porosity error [-]"])
        writer.writerows(rows)
    lines = [f"# Speed and accuracy on the leaking pipe at 27 kPa, its first {args.end:g} s", "",
             "| variant | cells | wall [s] | slot flow | centreline p_excess (of the peak) | centreline porosity |", "|---|---|---|---|---|---|"]
    for name, n, seconds, e_flow, e_p, e_n in rows:
        lines.append(f"| {name} | {n} | {seconds:.0f} | {100 * e_flow:+.2f}% | {100 * e_p:.2f}% | {e_n:.4f} |")
    lines += ["", "Errors against the reference run (the first row); wall times of two runs at a time on two cores."]
    text = "\n".join(lines) + "\n"
    with open(os.path.join(OUT, "speed_accuracy.md"), "w") as f:
        f.write(text)
    print(text)
    pyplot = plotting()
    if pyplot is not None:
        figure, axes = pyplot.subplots(1, 3, figsize=(13, 4))
        for axis, column, label in zip(axes, (3, 4, 5), ("slot flow, relative", "centreline p_excess, of the peak", "centreline porosity")):
            for row in rows[1:]:
                axis.plot(row[2], abs(row[column]), "o")
                axis.annotate(row[0], (row[2], abs(row[column])), fontsize=7)
            axis.set_xlabel("wall time [s]")
            axis.set_ylabel(f"error: {label}")
        figure.tight_layout()
        figure.savefig(os.path.join(OUT, "speed_accuracy.png"), dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
