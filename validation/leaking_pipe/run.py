#!/usr/bin/env python3
"""Leaking-pipe jet (seed 001, Ibrahim & Meguid 2021, Table 2) at the paper's four upstream
pressures, 10, 27, 60 and 190 kPa: the centreline excess pore pressure (the paper's Fig. 3),
the centreline porosity (Fig. 4) and the steady slot flowrate (Fig. 6).

Each run is examples/leaking_pipe_2d.toml (the paper's 324 x 60 cells) or, with --coarse,
examples/leaking_pipe_2d_coarse.toml (97 x 45, rows graded to 0.73 mm at the slot), with the slot pressure and the end time set.

Usage:
  python3 validation/leaking_pipe/run.py [--coarse] [--end SECONDS] [--ranks N] [--pressures 10,27,60,190]
                                         [--pressure-kind static|total] [--no-run]
--pressure-kind sets the slot's inlet (the scene's own when not given) and writes to out/<kind>/.
--no-run summarises and plots the runs already in out/ (several pressures may be run apart,
in parallel, and brought together afterwards).
Writes validation/leaking_pipe/out/<pressure>kPa/ (the runs), out/summary.csv (flowrate per
pressure) and, with matplotlib, out/centreline.png and out/flowrate.png, with the paper's
reported features marked: fluidization (the first pressure drop) at 27 kPa about 11.3 mm above
the slot, and a sharp rise of the flowrate beyond 27 kPa.
"""
import argparse
import csv
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCENE = os.path.join(ROOT, "examples", "leaking_pipe_2d.toml")
COARSE_SCENE = os.path.join(ROOT, "examples", "leaking_pipe_2d_coarse.toml")
QUICKSAND = os.environ.get("QUICKSAND", os.path.join(ROOT, "build", "quicksand"))  # another build: QUICKSAND=path


def scene_text(pressure_kpa, directory, coarse, pressure_kind):
    text = open(COARSE_SCENE if coarse else SCENE).read()
    text = re.sub(r"pressure = 27\.0e3 ", f"pressure = {pressure_kpa * 1e3:.1f} ", text)
    if pressure_kind:
        # the slot patch's pressure_kind (the only pressure inflow in the scene): set in place, or
        # added after its pressure
        if re.search(r'\npressure_kind = "[a-z]+"', text):
            text = re.sub(r'\npressure_kind = "[a-z]+"', f'\npressure_kind = "{pressure_kind}"', text)
        else:
            text = re.sub(r"(\npressure = [0-9.e+-]+ [^\n]*upstream pressure[^\n]*)", rf'\1\npressure_kind = "{pressure_kind}"', text)
    text = re.sub(r'directory = ".*"', f'directory = "{directory}"', text)
    return text


def last_profile(path):
    """The probe's last sample: arc length and value columns."""
    rows = list(csv.reader(open(path)))[1:]
    last = max(float(r[0]) for r in rows)
    return [(float(r[1]), float(r[5])) for r in rows if float(r[0]) == last]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--coarse", action="store_true")
    parser.add_argument("--end", type=float, default=3.0)
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--pressures", default="10,27,60,190")
    parser.add_argument("--pressure-kind", choices=["static", "total"])
    parser.add_argument("--no-run", action="store_true")
    args = parser.parse_args()
    out = os.path.join(HERE, "out", args.pressure_kind) if args.pressure_kind else os.path.join(HERE, "out")
    os.makedirs(out, exist_ok=True)
    summary = []
    for kpa in [float(p) for p in args.pressures.split(",")]:
        directory = os.path.join(out, f"{kpa:g}kPa")
        scene = os.path.join(out, f"leaking_pipe_{kpa:g}kPa.toml")
        open(scene, "w").write(scene_text(kpa, directory, args.coarse, args.pressure_kind))
        if not args.no_run:
            command = [QUICKSAND, "run", scene, "--end", str(args.end), "--overwrite", "--quiet"]
            if args.ranks > 1:
                command = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-n", str(args.ranks)] + command
            print(" ".join(command), flush=True)
            result = subprocess.run(command, capture_output=True, text=True)
            print(result.stdout.strip().splitlines()[-1] if result.stdout.strip() else result.stderr, flush=True)
            if result.returncode != 0:
                print(result.stderr, file=sys.stderr)
                continue
        flow = list(csv.reader(open(os.path.join(directory, "monitor_slot_flow.csv"))))
        # fluid volume flow into the domain per metre of slot [m2/s] -> litres per hour per metre
        volume_flow = float(flow[-1][2])
        summary.append((kpa, volume_flow, volume_flow * 1000.0 * 3600.0))
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["pressure [kPa]", "slot volume flow [m2/s]", "slot volume flow [L/(h m)]"])
        writer.writerows(summary)
    for row in summary:
        print(f"{row[0]:6g} kPa: slot flow {row[1]:.4g} m2/s ({row[2]:.4g} L/h per metre of slot)")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not found: CSV only")
        return
    fig, (ax_p, ax_n) = plt.subplots(1, 2, figsize=(10, 4.5))
    for kpa, _, _ in summary:
        directory = os.path.join(out, f"{kpa:g}kPa")
        p = last_profile(os.path.join(directory, "probe_centreline_p_excess.csv"))
        n = last_profile(os.path.join(directory, "probe_centreline_eps_f.csv"))
        ax_p.plot([v / 1e3 for _, v in p], [s * 1e3 for s, _ in p], label=f"{kpa:g} kPa")
        ax_n.plot([v for _, v in n], [s * 1e3 for s, _ in n], label=f"{kpa:g} kPa")
    ax_p.axhline(11.3, color="k", ls=":", lw=0.8, label="seed 001: first drop at 27 kPa, 11.3 mm")
    ax_p.set_xlabel("excess pore pressure [kPa]")
    ax_p.set_ylabel("height above the slot [mm]")
    ax_n.set_xlabel("porosity [-]")
    for ax in (ax_p, ax_n):
        ax.legend(fontsize=8)
    fig.suptitle(f"Leaking pipe, centreline at t = {args.end:g} s" + (" (coarse mesh)" if args.coarse else ""))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "centreline.png"), dpi=120)
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot([r[0] for r in summary], [r[2] for r in summary], "o-")
    ax.axvline(27, color="k", ls=":", lw=0.8, label="seed 001: flowrate rises sharply beyond 27 kPa")
    ax.set_xlabel("upstream pressure [kPa]")
    ax.set_ylabel("slot flowrate [L/h per metre of slot]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "flowrate.png"), dpi=120)


if __name__ == "__main__":
    main()
