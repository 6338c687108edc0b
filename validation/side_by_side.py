#!/usr/bin/env python3
"""One scene in both engines, side by side: the same outputs from CFD-DEM and the two-fluid model.

  python3 validation/side_by_side.py SCENE.toml [--end T] [--out DIR] [--no-run]

Runs `quicksand run SCENE --model cfd-dem` and `--model tfm` (one core each, one after the other)
into DIR/cfd-dem and DIR/tfm (default validation/side_by_side/out/<scene>), then compares what
both engines write under the same names (run_two_fluid.hpp, run_cfd_dem.hpp):
  monitors   every monitor_*.csv column at the last row both have;
  probes     every probe_*_*.csv at the last output both have: the profile's mean, its largest
             value and the largest difference along it;
  fields     eps_f and p_excess of the last field output: the mean over the cells and the largest
             cell-by-cell difference;
  protocol   the step at which the bed failed and the gradient there, if the scene has one;
and the wall time of each run and their ratio. Writes DIR/side_by_side.csv and .md (one row per
quantity: the CFD-DEM value, the two-fluid value, their difference relative to the CFD-DEM value)
and DIR/profiles.png (each probe's last profile from both engines). Comparisons, not checks: it
exits 0 when both runs finished and the table was written, 1 otherwise. The cases that assert
(upward_seepage, effective_stress) set their own tolerances. A scene with a [protocol] holds
each pressure step until that engine's bed settles, so the two engines reach a step at other
times: compare such runs step by step (the protocol rows, upward_seepage/run.py), not at a time.
"""
import argparse
import csv
import math
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
QUICKSAND = os.environ.get("QUICKSAND", os.path.join(ROOT, "build", "quicksand"))
ENGINES = ("cfd-dem", "tfm")

sys.path.insert(0, HERE)
from verdicts import plotting  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], [list(map(float, r)) for r in rows[1:] if r]


def run(scene, engine, directory, end):
    text = open(scene).read()
    text = re.sub(r'\ndirectory = "[^"]*"', "", text)
    text = text.replace("[output]\n", f'[output]\ndirectory = "{directory}"\n', 1) if "[output]\n" in text else \
        text + f'\n[output]\ndirectory = "{directory}"\n'
    # The copy goes into the output folder; a relative packing file (the one path a scene reads
    # from beside itself) is made absolute so that it still names the same file.
    here = os.path.dirname(os.path.abspath(scene))
    text = re.sub(r'\nfile = "([^"/][^"]*)"', lambda m: f'\nfile = "{os.path.join(here, m.group(1))}"', text)
    os.makedirs(directory, exist_ok=True)
    copy = os.path.join(os.path.dirname(directory), f"{engine}.toml")
    with open(copy, "w") as f:
        f.write(text)
    command = [QUICKSAND, "run", copy, "--model", engine, "--overwrite", "--quiet"] + (["--end", str(end)] if end else [])
    print("running:", " ".join(command), flush=True)
    started = time.time()
    result = subprocess.run(command, capture_output=True, text=True)
    elapsed = time.time() - started
    with open(os.path.join(directory, "run.log"), "w") as f:
        f.write(result.stdout + result.stderr)
    if result.returncode != 0:
        sys.exit(f"side_by_side: the {engine} run failed (exit {result.returncode}); see {directory}/run.log")
    with open(os.path.join(directory, "wall_seconds"), "w") as f:
        f.write(f"{elapsed:.2f}\n")


def common_files(directories, pattern):
    names = [set(f for f in os.listdir(d) if re.fullmatch(pattern, f)) for d in directories]
    return sorted(set.intersection(*names))


def relative(a, b):
    return (b - a) / abs(a) if a != 0 else (0.0 if b == 0 else math.inf)


def last_fields(directory):
    import h5py
    files = sorted(f for f in os.listdir(directory) if re.fullmatch(r"fields_\d{6}\.h5", f))
    with h5py.File(os.path.join(directory, files[-1]), "r") as h5:
        return {name: h5[f"/fields/{name}"][...].ravel() for name in ("eps_f", "p_excess") if f"/fields/{name}" in h5}, \
            float(h5.attrs["time"])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("scene")
    parser.add_argument("--end", type=float, default=None)
    parser.add_argument("--out", default=None)
    parser.add_argument("--no-run", action="store_true")
    args = parser.parse_args()
    out = args.out or os.path.join(HERE, "side_by_side", "out", os.path.splitext(os.path.basename(args.scene))[0])
    directories = {e: os.path.join(out, e) for e in ENGINES}
    if not args.no_run:
        for e in ENGINES:
            run(args.scene, e, directories[e], args.end)

    rows = []  # (quantity, cfd-dem, tfm)
    dem_dir, tfm_dir = directories["cfd-dem"], directories["tfm"]
    for name in common_files(directories.values(), r"monitor_.+\.csv"):
        (header, a), (_, b) = read_csv(os.path.join(dem_dir, name)), read_csv(os.path.join(tfm_dir, name))
        # The last time both reached.
        t = min(a[-1][0], b[-1][0])
        ra = min(a, key=lambda r: abs(r[0] - t))
        rb = min(b, key=lambda r: abs(r[0] - t))
        for k in range(1, len(header)):
            rows.append((f"{name[:-4]}: {header[k]} at t = {t:.4g} s", ra[k], rb[k]))
    profiles = {}
    for name in common_files(directories.values(), r"probe_.+\.csv"):
        (header, a), (_, b) = read_csv(os.path.join(dem_dir, name)), read_csv(os.path.join(tfm_dir, name))
        # The output times both have: CFD-DEM writes at the first fluid step on or after an output
        # time, the two-fluid model lands on it, so the two match to within a step.
        tb_all = sorted(set(r[0] for r in b))
        pairs = [(ta, min(tb_all, key=lambda x: abs(x - ta))) for ta in sorted(set(r[0] for r in a))]
        pairs = [(ta, tb) for ta, tb in pairs if abs(ta - tb) <= 1e-6 + 1e-3 * max(abs(ta), 1e-3)]
        if not pairs:
            continue
        t, t_b = pairs[-1]
        pa = [r for r in a if r[0] == t]
        pb = [r for r in b if r[0] == t_b]
        va, vb = [r[-1] for r in pa], [r[-1] for r in pb]
        profiles[name[:-4]] = ([r[1] for r in pa], va, vb, header[-1], t)
        rows.append((f"{name[:-4]}: mean along the line at t = {t:.4g} s", sum(va) / len(va), sum(vb) / len(vb)))
        rows.append((f"{name[:-4]}: largest value", max(va), max(vb)))
        rows.append((f"{name[:-4]}: largest difference along the line (absolute)", None, max(abs(x - y) for x, y in zip(va, vb))))
    try:
        (fa, ta), (fb, tb) = last_fields(dem_dir), last_fields(tfm_dir)
        for field in sorted(set(fa) & set(fb)):
            rows.append((f"{field}: mean over the cells, last output (t = {ta:.4g} / {tb:.4g} s)", float(fa[field].mean()), float(fb[field].mean())))
            rows.append((f"{field}: largest cell-by-cell difference (absolute)", None, float(abs(fa[field] - fb[field]).max())))
    except ImportError:
        print("h5py is missing (./setup installs python3-h5py): the fields are not compared")
    if all(os.path.exists(os.path.join(d, "protocol.csv")) for d in directories.values()):
        steps = {}
        for e, d in directories.items():
            header, data = read_csv(os.path.join(d, "protocol.csv"))
            failed = [r for r in data if r[header.index("failed [1]")] > 0]
            steps[e] = (failed[0][0], failed[0][header.index("gradient [1]")]) if failed else (math.nan, math.nan)
        if not all(math.isnan(v[0]) for v in steps.values()):
            rows.append(("protocol: the step the bed failed at", steps["cfd-dem"][0], steps["tfm"][0]))
            rows.append(("protocol: the gradient there", steps["cfd-dem"][1], steps["tfm"][1]))
    seconds = {e: float(open(os.path.join(d, "wall_seconds")).read()) for e, d in directories.items()}
    rows.append(("wall time of the run [s]", seconds["cfd-dem"], seconds["tfm"]))

    with open(os.path.join(out, "side_by_side.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["quantity", "cfd-dem", "tfm", "tfm - cfd-dem, relative to cfd-dem"])
        for q, a, b in rows:
            if a is None:  # a difference itself
                writer.writerow([q, "", "", repr(b)])
            else:
                writer.writerow([q, repr(a), repr(b), "" if a == 0 else repr(relative(a, b))])
    lines = [f"# {os.path.basename(args.scene)} in both engines", "", "| quantity | CFD-DEM | two-fluid | difference |", "|---|---|---|---|"]
    for q, a, b in rows:
        if a is None:
            lines.append(f"| {q} | | | {b:.4g} |")
        else:
            lines.append(f"| {q} | {a:.4g} | {b:.4g} | {'-' if a == 0 else f'{100 * relative(a, b):+.1f}%'} |")
    lines += ["", f"The two-fluid run took {seconds['tfm'] / seconds['cfd-dem']:.3g} of CFD-DEM's wall time "
              f"({seconds['tfm']:.1f} s against {seconds['cfd-dem']:.1f} s, one core each)."]
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "side_by_side.md"), "w") as f:
        f.write(text)
    print(text)

    pyplot = plotting()
    if pyplot is not None and profiles:
        figure, axes = pyplot.subplots(1, len(profiles), figsize=(5 * len(profiles), 4), squeeze=False)
        for axis, (name, (arc, va, vb, quantity, t)) in zip(axes[0], profiles.items()):
            axis.plot(arc, va, "o-", label="CFD-DEM")
            axis.plot(arc, vb, "s-", label="two-fluid")
            axis.set_xlabel("arc length along the probe [m]")
            axis.set_ylabel(quantity)
            axis.set_title(f"{name}, t = {t:.4g} s", fontsize=9)
            axis.legend(fontsize=8)
        figure.tight_layout()
        figure.savefig(os.path.join(out, "profiles.png"), dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
