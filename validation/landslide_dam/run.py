#!/usr/bin/env python3
"""Permeameter tests on the fine soil of a landslide dam (seed 004), quasi-2D CFD-DEM.

Runs examples/landslide_dam_fine.toml (or --scene) at the seed's four dry densities, F1-F4
(1.78, 1.82, 1.86, 1.90 g/cm3: the specimen region's eps_s = dry density / 2.65), each with the
scene's stepped-gradient protocol, and writes
  out/<case>/                 the runs (each keeps its packing.txt and reuses it)
  out/permeameter.csv         one row per case and gradient step: gradient, discharge velocity
                              (the mean over the step's second half), heave, whether the step
                              held, settled or failed
  out/cases.csv               per case: the dry density reached, the Darcy fit's k and R^2, i_c
  out/summary.csv, summary.md the checks below, and the run times
  out/permeameter.png         discharge velocity and heave against the gradient, the fits
and exits 1 when a check fails.

The seed's figures (Table 4, its CFD-DEM model and its laboratory columns):
  case  dry density  k model   i_c model  k lab    i_c lab
  F1    1.78         7.35e-4   1.35       7.11e-4  1.13
  F2    1.82         5.41e-4   1.45       5.83e-4  1.26
  F3    1.86         1.91e-4   2.15       2.07e-4  2.30
  F4    1.90         1.16e-4   2.35       1.03e-4  2.49
with failure by flowing soil (the whole specimen lifting, its effective stress gone) in all four.

How each figure is read from a run, as the seed reads its own (its Sec. 4.2):
  dry density   2.65 g/cm3 times the solids fraction of the packed specimen (protocol.csv's
                first row: the members' area over the specimen's, its height from the centroid);
                checked within 1% of the case's, the precondition of the comparison.
  k             the Darcy fit v = k i through the origin over the steps that held below i_c
                (least squares), v each step's mean discharge velocity over its second half (the
                outlet's monitor); the seed fits a line to i against v, R^2 > 0.9.
  i_c           the mean of the first step's gradient at which the specimen did not hold (failed:
                its heave past protocol.failure_heave, 1% of its height, the whole specimen
                lifting) and the last step's that held: the seed's "when v0 just fluctuated and
                the former one".
  failure mode  flowing soil: the specimen lifts as a whole, the particles of every one of seven
                columns across it rising on the mean over the failed step (out/<case>/particles_*.h5,
                written every output.fields_every); piping would open one column, leave the others.
The k and i_c checks are within 15% of the model's and, separately, of the laboratory's; the
first failed step's gradient is checked at or above Terzaghi's (G_s - 1)(1 - n) at the bed's
porosity (the seepage must carry the buoyant weight before the bed lifts; the walls only add).

Matched with the seed: the box, the cells, the grading (Table 1, scaled to 100%), the 7-disc
clusters of the 2 mm grains, the contact stiffnesses and frictions, both time steps, the drag law
(Ergun below n = 0.8, Wen-Yu above), the gradient steps' sizes. Not matched: the drag's diameter
(each disc its own; the seed's Eq. 4 takes a cell's mean grain diameter), the damping (our
restitution 0.3; PFC's local damping), the hold of each step (ours until steady or hold_max;
the seed's over three days of computing each), the packing (our lid presses the weightless
grains; the seed's lowers a top wall on its generated layers).

Usage:
  python3 validation/landslide_dam/run.py [--scene FILE] [--cases F1,F2,F3,F4] [--no-run] [--threads N]
                                          [--holds MIN,MAX]
QUICKSAND=path runs another build; --no-run only summarises the runs already in out/.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from verdicts import Check, plotting, read_csv, run_logged, seconds, substitute, summary_line, write_summary  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCENE = os.path.join(ROOT, "examples", "landslide_dam_fine.toml")
QUICKSAND = os.environ.get("QUICKSAND", os.path.join(ROOT, "build", "quicksand"))
OUT = os.path.join(HERE, "out")
GRAIN_DENSITY = 2.65  # g/cm3, seed 004 Table 3

# Seed 004, Table 4: dry density [g/cm3], k model, i_c model, k lab [m/s], i_c lab.
SEED = {
    "F1": (1.78, 7.35e-4, 1.35, 7.11e-4, 1.13),
    "F2": (1.82, 5.41e-4, 1.45, 5.83e-4, 1.26),
    "F3": (1.86, 1.91e-4, 2.15, 2.07e-4, 2.30),
    "F4": (1.90, 1.16e-4, 2.35, 1.03e-4, 2.49),
}
SOURCE = "seed 004 Table 4"
TOLERANCE = 0.15       # the comparison the seed's model makes with its laboratory, within 15%
DENSITY_TOLERANCE = 0.01


def case_scene(text, case, directory, holds=None):
    density = SEED[case][0]
    if holds:
        text = substitute(text, r"^hold_min = .*$", f"hold_min = {holds[0]}", "protocol.hold_min")
        text = substitute(text, r"^hold_max = .*$", f"hold_max = {holds[1]}", "protocol.hold_max")
    text = substitute(text, r"^eps_s = \[[^\]]*\]", f"eps_s = [{density / GRAIN_DENSITY:.6f}]", "the specimen's eps_s")
    text = substitute(text, r'^directory = "[^"]*"', f'directory = "{directory}"', "output.directory")
    return substitute(text, r'^title = "[^"]*"', f'title = "Landslide-dam permeameter, fine soil {case} (seed 004)"', "title")


def run(case, scene_file, threads, holds):
    directory = os.path.join(OUT, case)
    os.makedirs(OUT, exist_ok=True)
    scene = os.path.join(OUT, f"scene_{case}.toml")
    with open(scene, "w") as f:
        f.write(case_scene(open(scene_file).read(), case, directory, holds))
    run_logged([QUICKSAND, "run", scene, "--overwrite", "--threads", str(threads)], OUT, case)


def domain_length(case):
    """The domain's [x, y, z] lengths [m] of the case's scene as run.py wrote it."""
    import tomllib
    with open(os.path.join(OUT, f"scene_{case}.toml"), "rb") as f:
        return tomllib.load(f)["domain"]["length"]


def step_discharges(directory, steps, length):
    """Each step's discharge velocity [m/s] as the mean over the step's second half of the outlet
    monitor's volume flow over the specimen's cross-section, length[0] x length[1] (protocol.csv's
    is the step's last value, and the discharge swings while the specimen rearranges)."""
    flow = read_csv(os.path.join(directory, "monitor_discharge.csv"))
    means = []
    for s in steps:
        middle = 0.5 * (s["time_start"] + s["time_end"])
        q = [r["fluid_volume_flow"] for r in flow if middle < r["time"] <= s["time_end"] * (1 + 1e-12)]
        means.append(abs(sum(q) / len(q)) / (length[0] * length[1]) if q else s["discharge_velocity"])
    return means


def darcy_fit(steps):
    """k of v = k i through the origin (least squares), and the R^2 of i = v / k about the mean."""
    if not steps:
        return float("nan"), float("nan")
    i = [s["gradient"] for s in steps]
    v = [s["discharge_velocity"] for s in steps]
    k = sum(a * b for a, b in zip(i, v)) / sum(a * a for a in i)
    mean = sum(i) / len(i)
    total = sum((a - mean) ** 2 for a in i)
    residual = sum((a - b / k) ** 2 for a, b in zip(i, v))
    return k, (1.0 - residual / total) if total > 0 else float("nan")


def critical(steps):
    """(i_c, the index of the first step that did not hold): a step holds unless the specimen
    failed in it (heave past protocol.failure_heave). Not settling by hold_max does not count: past
    the first step the specimen does not come to rest within hold_max at any gradient (hundreds of
    its discs, at every depth, still rearranging at 1-5 mm/s, the discharge swinging within the
    step), while it stands until the heave says it lifts (protocol.csv's settled column says which
    steps settled)."""
    for n, s in enumerate(steps):
        if s["failed"]:
            before = steps[n - 1]["gradient"] if n > 0 else 0.0
            return 0.5 * (before + s["gradient"]), n
    return float("nan"), None


def column_rise(directory, failed_step, width, columns=7):
    """The mean rise [m] over the failed step of the particles in each of `columns` columns across
    the specimen's width [m] (by their place at the step's start), from the particle files written
    nearest its start and its end; None where they are missing."""
    import h5py
    snapshots = []
    for name in sorted(f for f in os.listdir(directory) if f.startswith("particles_") and f.endswith(".h5")):
        with h5py.File(os.path.join(directory, name), "r") as f:
            snapshots.append((float(f.attrs["time"]), name))
    before = [s for s in snapshots if s[0] <= failed_step["time_start"] + 1e-9]
    after = [s for s in snapshots if s[0] >= failed_step["time_end"] - 1e-9] or snapshots[-1:]
    if not before or not after or after[0][0] <= before[-1][0]:
        return None

    def places(name):
        with h5py.File(os.path.join(directory, name), "r") as f:
            return {int(i): x for i, x in zip(f["fields/id"][()], f["particles/position"][()])}

    start, end = places(before[-1][1]), places(after[0][1])
    rise, count = [0.0] * columns, [0] * columns
    for i, x in start.items():
        if i in end:
            c = min(columns - 1, int(columns * x[0] / width))
            rise[c] += end[i][2] - x[2]
            count[c] += 1
    return [r / n if n else 0.0 for r, n in zip(rise, count)]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scene", default=SCENE)
    parser.add_argument("--cases", default="F1,F2,F3,F4")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--holds", default="", help="MIN,MAX: each step's hold_min and hold_max [s] instead of the scene's")
    parser.add_argument("--no-run", action="store_true")
    args = parser.parse_args()
    holds = None
    if args.holds:
        try:
            holds = [float(h) for h in args.holds.split(",")]
        except ValueError:
            holds = []
        if len(holds) != 2 or not 0 < holds[0] <= holds[1]:
            sys.exit(f"--holds {args.holds!r}: give MIN,MAX in seconds, 0 < MIN <= MAX")
    cases = [c.strip() for c in args.cases.split(",") if c.strip()]
    for c in cases:
        if c not in SEED:
            sys.exit(f"--cases: {c!r} is not one of {', '.join(SEED)}")
    if not args.no_run:
        for c in cases:
            run(c, args.scene, args.threads, holds)

    checks, notes, rows, results = [], [], [], {}
    for c in cases:
        path = os.path.join(OUT, c, "protocol.csv")
        if not os.path.exists(path):
            checks.append(Check(f"{c}: a run to judge", 0.0, 1.0, f"{path} is missing (run without --no-run)", "absolute"))
            continue
        steps = read_csv(path)
        length = domain_length(c)
        for s, v in zip(steps, step_discharges(os.path.join(OUT, c), steps, length)):
            s["discharge_velocity"] = v
        density, k_model, ic_model, k_lab, ic_lab = SEED[c]
        reached = GRAIN_DENSITY * (1.0 - steps[0]["porosity"])
        i_c, first_unheld = critical(steps)
        held = steps if first_unheld is None else steps[:first_unheld]
        k, r2 = darcy_fit(held)
        results[c] = (reached, k, r2, i_c, steps, first_unheld)
        for n, s in enumerate(steps):
            rows.append([c, int(s["step"]), s["pressure"], s["gradient"], s["discharge_velocity"], s["heave"],
                         int(first_unheld is None or n < first_unheld), int(s["settled"]), int(s["failed"])])
        checks.append(Check(f"{c}: dry density of the packed specimen", reached, density,
                            f"{SOURCE} (the case's; the comparison's precondition)", "relative", DENSITY_TOLERANCE, "g/cm3"))
        checks.append(Check(f"{c}: k, Darcy fit over the steps that held", k, k_model, f"{SOURCE}, CFD-DEM model", "relative",
                            TOLERANCE, "m/s"))
        checks.append(Check(f"{c}: k against the laboratory's", k, k_lab, f"{SOURCE}, laboratory", "relative", TOLERANCE, "m/s"))
        checks.append(Check(f"{c}: Darcy fit's R^2", r2, 0.9, "seed 004 Sec. 4.2.1: R^2 above 0.9", "at least"))
        # The bed cannot lift before the seepage carries its buoyant weight: the first failed
        # step is at or above Terzaghi's i_c at its porosity (the walls' friction can only add).
        terzaghi = (GRAIN_DENSITY - 1.0) * (1.0 - steps[0]["porosity"])
        if first_unheld is not None:
            checks.append(Check(f"{c}: first failed step's gradient against Terzaghi's (G_s - 1)(1 - n)", steps[first_unheld]["gradient"],
                                terzaghi, f"Terzaghi at the bed's initial porosity n = {steps[0]['porosity']:.4f}", "at least"))
        checks.append(Check(f"{c}: critical gradient i_c", i_c, ic_model, f"{SOURCE}, CFD-DEM model", "relative", TOLERANCE))
        checks.append(Check(f"{c}: i_c against the laboratory's", i_c, ic_lab, f"{SOURCE}, laboratory", "relative", TOLERANCE))
        rise = column_rise(os.path.join(OUT, c), steps[first_unheld], length[0]) if first_unheld is not None else None
        if rise is None:
            checks.append(Check(f"{c}: failure by flowing soil, columns rising at the failed step", 0.0, 1.0,
                                "a failed step and its particle files (out/<case>/particles_*.h5)", "absolute"))
        else:
            rising = sum(1 for r in rise if r > 0.0) / len(rise)
            checks.append(Check(f"{c}: failure by flowing soil, share of seven columns across the specimen rising at the failed step", rising, 1.0,
                                "seed 004 Sec. 4.2: the whole specimen floats up (flowing soil), in every case", "at least"))
        notes.append(f"- {c}: dry density {reached:.3f} g/cm3, k = {k:.3g} m/s (R^2 {r2:.3f}), i_c = {i_c:.3g}; "
                     f"run {seconds(OUT, c):.0f} s; {summary_line(OUT, c)}")

    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, "permeameter.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["case", "step [1]", "pressure [Pa]", "gradient [1]", "discharge_velocity [m/s]", "heave [1]", "held [1]",
                         "settled [1]", "failed [1]"])
        writer.writerows(rows)
    with open(os.path.join(OUT, "cases.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["case", "dry_density [g/cm3]", "k [m/s]", "r2 [1]", "i_c [1]", "k_model [m/s]", "i_c_model [1]", "k_lab [m/s]",
                         "i_c_lab [1]"])
        for c, (reached, k, r2, i_c, _, _) in results.items():
            writer.writerow([c, reached, k, r2, i_c, SEED[c][1], SEED[c][2], SEED[c][3], SEED[c][4]])

    pyplot = plotting()
    if pyplot is not None and results:
        figure, (left, right) = pyplot.subplots(1, 2, figsize=(10, 4))
        for c, (reached, k, r2, i_c, steps, first_unheld) in results.items():
            gradient = [s["gradient"] for s in steps]
            line, = left.plot(gradient, [s["discharge_velocity"] for s in steps], "o-", label=f"{c} ({reached:.2f} g/cm3)")
            left.plot([0, max(gradient)], [0, k * max(gradient)], ":", color=line.get_color())
            left.plot([0, SEED[c][2]], [0, SEED[c][1] * SEED[c][2]], "--", color=line.get_color(), alpha=0.5)
            right.plot(gradient, [100 * s["heave"] for s in steps], "o-", color=line.get_color(), label=c)
            right.axvline(SEED[c][2], linestyle="--", color=line.get_color(), alpha=0.5)
        left.set_xlabel("hydraulic gradient i")
        left.set_ylabel("discharge velocity v [m/s]")
        left.set_title("dotted: our Darcy fit; dashed: the seed's model k to its i_c", fontsize=9)
        left.legend(fontsize=8)
        right.set_xlabel("hydraulic gradient i")
        right.set_ylabel("heave [%]")
        right.set_title("dashed: the seed's model i_c", fontsize=9)
        figure.tight_layout()
        figure.savefig(os.path.join(OUT, "permeameter.png"), dpi=120)
    return write_summary(OUT, "Landslide-dam permeameter, fine soils F1-F4 (seed 004), CFD-DEM", checks, notes)


if __name__ == "__main__":
    sys.exit(main())
