#!/usr/bin/env python3
"""Leaking-pipe jet (seed 001, Ibrahim & Meguid 2021, Table 2) at the paper's four upstream
pressures, 10, 27, 60 and 190 kPa: the centreline excess pore pressure (the paper's Fig. 3),
the centreline porosity (Fig. 4) and the steady slot flowrate (Fig. 6), with verdicts.

Each run is examples/leaking_pipe_2d.toml (the paper's 324 x 60 cells) or, with --coarse,
examples/leaking_pipe_2d_coarse.toml (97 x 45, rows graded to 0.73 mm at the slot), with the slot pressure and the end time set.

Usage:
  python3 validation/leaking_pipe/run.py [--coarse] [--end SECONDS] [--ranks N] [--pressures 10,27,60,190]
                                         [--pressure-kind static|total] [--no-run]
--pressure-kind sets the slot's inlet (the scene's own when not given) and writes to out/<kind>/.
--no-run summarises and plots the runs already in out/ (several pressures may be run apart,
in parallel, and brought together afterwards).
Writes validation/leaking_pipe/out/<pressure>kPa/ (the runs), out/flowrate.csv (flowrate per
pressure), out/summary.csv and summary.md (the checks, verdicts.py) and, with matplotlib,
out/centreline.png and out/flowrate.png, with the paper's reported features marked.

The checks (the paper gives its flowrates only as a figure against the experiment's, so the
flows themselves are reported, not judged):
  * each run's slot flow steady over the last tenth of the run (within 2%): the paper's
    flowrates are steady ones, and a comparison holds only at a steady state;
  * at 10 kPa the largest centreline porosity against the paper's about 0.9 at the slot
    (Fig. 4), within 0.1;
  * at 27 kPa the sand loose (porosity above 0.4) from the slot up to at least the paper's first
    pressure drop, 11.3 mm above it, less the probe's 2 mm spacing;
  * the flowrate's rise beyond 27 kPa: Q(60 kPa) / Q(27 kPa) at least 60/27, the ratio of
    seepage through a bed that stays put (Darcy; inertia makes it less), so a larger one says
    the bed opened ("a relatively high increase in flowrate beyond 27 kPa").
Exits 1 when a check fails, 2 when a run fails.
"""
import argparse
import csv
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from verdicts import Check, plotting, write_summary  # noqa: E402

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


LOOSE_POROSITY = 0.4  # above the packed bed's 0.35 and its as-filled 0.38
PROBE_SPACING_MM = 2.0  # the centreline probe's 151 points over 0.3 m
PAPER = "Ibrahim & Meguid 2021 (seed 001)"


def loose_height_mm(porosity):
    """How far above the slot the centreline stays loose, from the slot up [mm]."""
    height = 0.0
    for s, value in porosity:
        if value <= LOOSE_POROSITY:
            break
        height = s * 1e3
    return height


def slot_flow(directory):
    """(time, fluid volume flow into the domain per metre of slot [m2/s]) of the slot monitor."""
    rows = list(csv.reader(open(os.path.join(directory, "monitor_slot_flow.csv"))))[1:]
    return [(float(r[0]), float(r[2])) for r in rows]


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
    runs = {}  # kPa -> (flow history, centreline excess pressure, centreline porosity)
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
                sys.exit(2)
        runs[kpa] = (slot_flow(directory), last_profile(os.path.join(directory, "probe_centreline_p_excess.csv")),
                     last_profile(os.path.join(directory, "probe_centreline_eps_f.csv")))
    with open(os.path.join(out, "flowrate.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["pressure [kPa]", "slot volume flow [m2/s]", "slot volume flow [L/(h m)]"])
        for kpa, (flow, _, _) in runs.items():
            writer.writerow([kpa, flow[-1][1], flow[-1][1] * 1000.0 * 3600.0])

    checks = []
    mesh = "the coarse mesh" if args.coarse else "the paper's mesh"
    for kpa, (flow, _, porosity) in runs.items():
        end_time, last = flow[-1]
        earlier = [q for t, q in flow if t <= 0.9 * end_time]
        if earlier and last != 0.0:
            checks.append(Check(f"{kpa:g} kPa: slot flow change over the last tenth of the run", abs(last - earlier[-1]) / abs(last), 0.02,
                                "a steady state, as the paper's flowrates are", "at most"))
        checks.append(Check(f"{kpa:g} kPa: slot flow", last * 1000.0 * 3600.0, float("nan"),
                            f"{PAPER} Fig. 6 gives its flowrates only as a plot (29%, 10%, 1.5% off the experiment at 10, 27, 60 kPa)",
                            "reported", unit="L/(h m)"))
        checks.append(Check(f"{kpa:g} kPa: loose height on the centreline", loose_height_mm(porosity), float("nan"),
                            f"porosity above {LOOSE_POROSITY} from the slot up, {mesh}", "reported", unit="mm"))
    if 10.0 in runs:
        checks.append(Check("10 kPa: largest centreline porosity", max(v for _, v in runs[10.0][2]), 0.9,
                            f"{PAPER} Fig. 4: porosity peaking near 0.9 at the slot", "absolute", 0.1))
    if 27.0 in runs:
        checks.append(Check("27 kPa: loose from the slot up to the first pressure drop", loose_height_mm(runs[27.0][2]), 11.3,
                            f"{PAPER}: the first pressure drop at 27 kPa, 11.3 mm above the inlet (less the probe's spacing)",
                            "at least", PROBE_SPACING_MM, unit="mm"))
    if 27.0 in runs and 60.0 in runs and runs[27.0][0][-1][1] > 0.0:
        checks.append(Check("Q(60 kPa) / Q(27 kPa)", runs[60.0][0][-1][1] / runs[27.0][0][-1][1], 60.0 / 27.0,
                            f"{PAPER}: the flowrate rises sharply beyond 27 kPa; at least the pressure ratio, "
                            "Darcy seepage through a bed that stays put", "at least"))
    notes = [f"Runs: {mesh}, {args.end:g} s each, slot inlet " + (args.pressure_kind or "as the example's") +
             ", one run per pressure. Settings that differ from the paper's are listed in validation/leaking_pipe/README.md."]
    code = write_summary(out, "Leaking-pipe jet (seed 001)", checks, notes)

    pyplot = plotting()
    if pyplot is not None:
        fig, (ax_p, ax_n) = pyplot.subplots(1, 2, figsize=(10, 4.5))
        for kpa, (_, p, n) in runs.items():
            ax_p.plot([v / 1e3 for _, v in p], [s * 1e3 for s, _ in p], label=f"{kpa:g} kPa")
            ax_n.plot([v for _, v in n], [s * 1e3 for s, _ in n], label=f"{kpa:g} kPa")
        ax_p.axhline(11.3, color="k", ls=":", lw=0.8, label="seed 001: first drop at 27 kPa, 11.3 mm")
        ax_n.axvline(0.9, color="k", ls=":", lw=0.8, label="seed 001: about 0.9 at the slot, 10 kPa")
        ax_p.set_xlabel("excess pore pressure [kPa]")
        ax_p.set_ylabel("height above the slot [mm]")
        ax_n.set_xlabel("porosity [-]")
        for ax in (ax_p, ax_n):
            ax.legend(fontsize=8)
        fig.suptitle(f"Leaking pipe, centreline at t = {args.end:g} s" + (" (coarse mesh)" if args.coarse else ""))
        fig.tight_layout()
        fig.savefig(os.path.join(out, "centreline.png"), dpi=120)
        fig, ax = pyplot.subplots(figsize=(5, 4))
        ax.plot(list(runs), [flow[-1][1] * 1000.0 * 3600.0 for flow, _, _ in runs.values()], "o-", label="quicksand")
        ax.axvline(27, color="k", ls=":", lw=0.8, label="seed 001: flowrate rises sharply beyond 27 kPa")
        ax.set_xlabel("upstream pressure [kPa]")
        ax.set_ylabel("slot flowrate [L/h per metre of slot]")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "flowrate.png"), dpi=120)
    return code


if __name__ == "__main__":
    sys.exit(main())
