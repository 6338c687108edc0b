#!/usr/bin/env python3
"""Do the outer couplings give the same answer? The coarse leaking pipe at 27 kPa to 0.1 s
(examples/leaking_pipe_2d_coarse.toml) with each coupling at the scene's tolerance (1e-4), against
a reference run at tolerance 1e-6, compared where the paper reads its figures: the slot's flow at
0.1 s and the centreline probe's excess pressure and porosity (151 points) at 0.1 s.

The checks and their tolerances are the solver's acceptance criteria for a new coupling:
the slot flow within 1%, the centreline excess pressure within 2% of its peak, the porosity
within 0.01 at every probe point. All couplings converge to the same discrete equations, so the
reference may be any of them at the tight tolerance; the coupled iteration gets there in the
fewest iterations and is used.

    validation/benchmark_tfm_coupling/same_answer.py [--couplings segregated,anderson,coupled] [--end 0.1]

Prints a table and a verdict per coupling, writes same_answer.png beside the runs' directory if
matplotlib is there, and exits 1 when a check fails. About 15 minutes for the three couplings.
"""
import argparse
import csv
import pathlib
import re
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENE = ROOT / "examples" / "leaking_pipe_2d_coarse.toml"
EXE = ROOT / "build" / "quicksand"
FLOW_TOLERANCE = 0.01          # relative, slot flow
PRESSURE_TOLERANCE = 0.02      # of the centreline's peak excess pressure
POROSITY_TOLERANCE = 0.01      # absolute, at every probe point


def run(workdir, name, coupling, tolerance, end):
    text = SCENE.read_text()
    out = workdir / name
    text = re.sub(r'^directory = .*$', f'directory = "{out}"', text, flags=re.M)
    text = re.sub(r'^tolerance = .*$', f'tolerance = {tolerance}', text, flags=re.M)
    text = text.replace("[numerics]\n", f'[numerics]\ncoupling = "{coupling}"\n', 1)
    if tolerance < 1e-5:
        text = re.sub(r'^max_outer_iterations = .*$', 'max_outer_iterations = 200', text, flags=re.M)
    scene = workdir / f"{name}.toml"
    scene.write_text(text)
    done = subprocess.run([str(EXE), "run", str(scene), "--end", str(end), "--quiet"], capture_output=True, text=True)
    summary = [line for line in done.stdout.splitlines() if line.startswith("summary:")]
    if done.returncode != 0:
        sys.exit(f"{name}: the run failed (exit {done.returncode}):\n{done.stderr}")
    return out, (summary[0] if summary else "")


def last_block(path, column):
    """The probe's rows at its last output time: {arc length: value}."""
    with open(path) as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], [list(map(float, r)) for r in rows[1:]]
    index = next(i for i, h in enumerate(header) if h.startswith(column + " ["))
    last = rows[-1][0]
    return last, [r[index] for r in rows if r[0] == last]


def slot_flow(out):
    with open(out / "monitor_slot_flow.csv") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    index = next(i for i, h in enumerate(header) if h.startswith("fluid_volume_flow ["))
    return float(rows[-1][0]), float(rows[-1][index])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--couplings", default="segregated,anderson,coupled")
    parser.add_argument("--end", type=float, default=0.1)
    args = parser.parse_args()
    if not EXE.exists():
        sys.exit(f"{EXE} is missing: ./setup build first")
    workdir = pathlib.Path(tempfile.mkdtemp(prefix="quicksand_same_answer_"))
    print(f"runs in {workdir}")
    reference, line = run(workdir, "reference", "coupled", 1e-6, args.end)
    print(f"reference (coupled, tolerance 1e-6): {line}")
    t_ref, q_ref = slot_flow(reference)
    _, p_ref = last_block(reference / "probe_centreline_p_excess.csv", "p_excess")
    _, e_ref = last_block(reference / "probe_centreline_eps_f.csv", "eps_f")
    peak = max(abs(p) for p in p_ref)
    print(f"references: slot flow {q_ref:.6g} m2/s at t = {t_ref:g} s; centreline p_excess peak {peak:.1f} Pa")
    print(f"checks: slot flow within {FLOW_TOLERANCE:.0%}, p_excess within {PRESSURE_TOLERANCE:.0%} of the peak, "
          f"porosity within {POROSITY_TOLERANCE} at every point")
    failed = False
    results = {}
    for coupling in args.couplings.split(","):
        out, line = run(workdir, coupling, coupling, 1e-4, args.end)
        _, q = slot_flow(out)
        _, p = last_block(out / "probe_centreline_p_excess.csv", "p_excess")
        _, e = last_block(out / "probe_centreline_eps_f.csv", "eps_f")
        flow = (q - q_ref) / q_ref
        pressure = max(abs(a - b) for a, b in zip(p, p_ref)) / peak
        porosity = max(abs(a - b) for a, b in zip(e, e_ref))
        ok = abs(flow) <= FLOW_TOLERANCE and pressure <= PRESSURE_TOLERANCE and porosity <= POROSITY_TOLERANCE
        failed |= not ok
        results[coupling] = (p, e)
        print(f"{coupling:10s} slot flow {flow:+.2%}  p_excess {pressure:.2%} of the peak  porosity {porosity:.4f}  "
              f"{'PASS' if ok else 'FAIL'}   ({line.removeprefix('summary: ')[:110]})")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
        height = [0.3 * i / (len(p_ref) - 1) for i in range(len(p_ref))]
        left.plot(p_ref, height, "k-", label="reference (1e-6)")
        right.plot(e_ref, height, "k-", label="reference (1e-6)")
        for coupling, (p, e) in results.items():
            left.plot(p, height, "--", label=coupling)
            right.plot(e, height, "--", label=coupling)
        left.set_xlabel("p_excess [Pa]"), right.set_xlabel("porosity [-]"), left.set_ylabel("height [m]")
        left.legend(), right.legend()
        fig.savefig(workdir / "same_answer.png", dpi=120, bbox_inches="tight")
        print(f"plot: {workdir / 'same_answer.png'}")
    except ImportError:
        print("plot: matplotlib is not installed; none drawn")
    print("verdict:", "FAIL" if failed else "PASS")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
