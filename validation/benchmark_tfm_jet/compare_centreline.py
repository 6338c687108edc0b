#!/usr/bin/env python3
"""Compare jet runs along the centreline above the slot: at t = 0.1 .. 0.5 s, the height of the
cavity (eps_f > 0.8 from the slot up), the bed top (highest eps_f < 0.6) and the excess pressure
in the first cell above the slot, one column per run directory.

Usage: compare_centreline.py RUN_DIRECTORY [RUN_DIRECTORY ...]
Each directory holds probe_centreline_eps_f.csv and probe_centreline_p_excess.csv from
examples/mfix_jet_benchmark_2d.toml (or a variant of it).
"""
import csv
import sys


def profile(path, time):
    rows = list(csv.reader(open(path)))[1:]
    return [(float(r[3]), float(r[5])) for r in rows if abs(float(r[0]) - time) < 1e-9]


def features(directory, time):
    eps_f = profile(f"{directory}/probe_centreline_eps_f.csv", time)
    p_excess = profile(f"{directory}/probe_centreline_p_excess.csv", time)
    cavity = 0.0
    for y, value in eps_f[1:]:
        if value <= 0.8:
            break
        cavity = y
    bed_top = max([y for y, value in eps_f if value < 0.6] or [0.0])
    return cavity, bed_top, p_excess[1][1]


def main():
    directories = sys.argv[1:]
    if not directories:
        sys.exit(__doc__)
    print("t [s] | " + " | ".join(f"{d}: cavity, bed top [mm], p_excess above slot [Pa]" for d in directories))
    for time in (0.1, 0.2, 0.3, 0.4, 0.5):
        cells = []
        for d in directories:
            cavity, bed_top, pressure = features(d, time)
            cells.append(f"{cavity * 1e3:5.1f}, {bed_top * 1e3:5.1f}, {pressure:6.0f}")
        print(f"{time:.1f} | " + " | ".join(cells))


if __name__ == "__main__":
    main()
