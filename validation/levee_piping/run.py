#!/usr/bin/env python3
"""Levee piping under a rigid structure at 100 g (seed 002) in CFD-DEM.

Runs examples/levee_piping_100g.toml (or --scene) with its rising head into out/ and writes
  out/levee.csv       one row per structure record: time, the upstream head H (prototype metres),
                      the structure's settlement and tilt (prototype metres and degrees, from its
                      first row), and at the structure's toe the hydraulic gradient i, the
                      porosity n, Terzaghi's critical gradient i_c = (G_s - 1)(1 - n) and the
                      safety factor against piping i_c / i (seed 002's eq. 15 and Fig. 16)
  out/summary.csv, summary.md   the checks (verdicts.py) against the seed's figures
  out/settlement.png  settlement and tilt against the head (the seed's Fig. 15)
  out/safety.png      i, i_c and the safety factor at the toe against the head (its Fig. 16)
and exits 1 when a check fails.

Seed 002 (El Shamy & Aydin 2008, J. Geotech. Geoenviron. Eng. 134, 1385) reports, in prototype
units: the first significant settlement at H = 2.6 m (t = 1.6 s), complete failure at about
4.1 m just after 3 s, the toe's initial critical gradient about 0.919 and the smallest safety
factor about 1.9 (at H = 4.0 m). Each is checked within 15%. The seed does not state its
criteria for "significant settlement" and "failure" in numbers; this script's, in prototype
units for the 5 m wide structure:
  first significant settlement: the settlement over any 0.1 s of the record exceeds 0.05 m
                                (1% of the structure's width), after the first 0.1 s (the
                                structure's seating on the bed as the head starts);
  failure:                      the settlement since t = 0 exceeds 0.5 m (10% of its width) or
                                the tilt 5 degrees.
The toe is judged from the rise's start (protocol.ramp_after: the steady state under the first
head) to the failure; it is the column of cells beside the structure's downstream face (x from 0.30 to 0.3125 m
in the model): i is the excess pressure's drop between its two top cells over rho_f g dz, n the
top cell's porosity (the fluid fraction), as the seed evaluates it in its toe cell, each as its
running mean over 0.1 s about the record (the toe's pore pressure swings between records as the
grains vibrate; levee.csv keeps the records' own gradient beside the mean).

Usage:
  python3 validation/levee_piping/run.py [--scene FILE] [--end SECONDS] [--no-run] [--resume] [--threads N] [--out DIR]
                                         [--seed-fluid-step]
--no-run judges the run already in out/ (or DIR); --resume continues a killed run from its checkpoint.
QUICKSAND=path runs another build. The seed's run is hours on this machine (quicksand check
prints its particle-steps); --end shortens it (the checks past the end are then failures).
"""
import argparse
import math
import os
import re
import subprocess
import sys
import time
import tomllib

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from verdicts import Check, checkpoint_time, plotting, read_csv, write_summary  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCENE = os.path.join(ROOT, "examples", "levee_piping_100g.toml")
QUICKSAND = os.environ.get("QUICKSAND", os.path.join(ROOT, "build", "quicksand"))
OUT = os.path.join(HERE, "out")

SOURCE = "El Shamy & Aydin 2008 (seed 002)"
G_EARTH = 9.81       # [m/s2] the prototype's gravity: a head H [m] is rho_f g H of pressure
SETTLING_WINDOW = 0.1     # [s]
SETTLING_STEP = 0.05      # [m prototype] over the window: "significant"
SEATING = 0.1             # [s] the first part of the record left out of the settlement criterion
FAILED_SETTLEMENT = 0.5   # [m prototype]
FAILED_TILT = 5.0         # [deg]
SMOOTHING = 0.1           # [s] the toe's running means


def fail(message):
    print(f"levee_piping: {message}", file=sys.stderr)
    sys.exit(2)


def run_scene(scene_file, end, resume, threads, seed_fluid_step):
    """Runs the scene into OUT (its output directory set there, and the seed's fluid step if asked);
    returns the summary line."""
    text = open(scene_file).read()
    text = re.sub(r'(?m)^directory = "[^"]*"', f'directory = "{OUT}"', text)
    if seed_fluid_step:
        text = re.sub(r'(?m)^dt = .*$', "dt = 2.0e-5", text)
        text = re.sub(r'(?m)^dt_max = .*$', "dt_max = 2.0e-5", text)
    os.makedirs(OUT, exist_ok=True)
    run_file = os.path.join(OUT, "levee.toml")
    with open(run_file, "w") as f:
        f.write(text)
    at = checkpoint_time(OUT) if resume else None
    command = [QUICKSAND, "run", run_file, "--end", repr(end), "--quiet", "--threads", str(threads)]
    command += ["--restart"] if at is not None else ["--overwrite"]
    print(" ".join(command) + (f"   (from its checkpoint at {at:g} s)" if at is not None else ""), flush=True)
    started = time.time()
    result = subprocess.run(command, capture_output=True, text=True)
    with open(os.path.join(OUT, "run.log"), "a" if at is not None else "w") as f:
        f.write(result.stdout + result.stderr)
    if result.returncode != 0:
        print(result.stdout + result.stderr, file=sys.stderr)
        fail(f"the run failed (exit {result.returncode}) after {time.time() - started:.0f} s")
    return next((l for l in reversed(result.stdout.splitlines()) if l.startswith("summary:")), "")


def quaternion_angle(q, q0):
    """The rotation from q0 to q (unit quaternions w, x, y, z): its angle [deg] and, signed, its
    component about y [deg] (the structure's tilt in the x-z plane)."""
    w0, x0, y0, z0 = q0
    w, x, y, z = q
    # r = q * conj(q0)
    rw = w * w0 + x * x0 + y * y0 + z * z0
    rx = -w * x0 + x * w0 - y * z0 + z * y0
    ry = -w * y0 + x * z0 + y * w0 - z * x0
    rz = -w * z0 - x * y0 + y * x0 + z * w0
    if rw < 0:
        rw, rx, ry, rz = -rw, -rx, -ry, -rz
    vector = math.sqrt(rx * rx + ry * ry + rz * rz)
    angle = 2.0 * math.atan2(vector, rw)
    about_y = angle * ry / vector if vector > 0 else 0.0
    return math.degrees(angle), math.degrees(about_y)


def by_time(rows, field):
    """{time: [value at each probe point, bottom to top]} of a probe's CSV rows."""
    out = {}
    for r in rows:
        out.setdefault(round(r["time"], 9), []).append((r["z"], r[field]))
    return {t: [v for _, v in sorted(points)] for t, points in out.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scene", default=SCENE)
    parser.add_argument("--end", type=float)
    parser.add_argument("--no-run", action="store_true")
    parser.add_argument("--resume", action="store_true")
    parser.add_argument("--threads", type=int, default=2, help="the DEM's threads (2: this machine's cores)")
    parser.add_argument("--seed-fluid-step", action="store_true",
                        help="the seed's fluid step, 2e-5 s, in place of the scene's 1e-4 s (2.3 times the fluid's cost)")
    parser.add_argument("--out", help="the run's folder (out/ beside this script by default)")
    args = parser.parse_args()
    global OUT
    if args.out:
        OUT = os.path.abspath(args.out)
    with open(args.scene, "rb") as f:
        scene = tomllib.load(f)
    end = args.end if args.end is not None else scene["time"]["end"]
    summary = "" if args.no_run else run_scene(args.scene, end, args.resume, args.threads, args.seed_fluid_step)

    protocol = scene["protocol"]
    g_level = scene.get("centrifuge", {}).get("g_level", 1.0)
    g_model = abs(scene["domain"]["gravity"][2]) * g_level
    rho_f, rho_s = scene["fluid"]["density"], scene["solids"][0]["density"]
    structure = scene["dem"]["structures"][0]
    scale = g_level  # model lengths x N = the prototype's
    nodes_z = scene["domain"]["length"][2]
    dz = nodes_z / scene["mesh"]["cells"][2]

    def head(t):
        """The upstream head difference in prototype metres at model time t."""
        rising = max(t - protocol.get("ramp_after", 0.0), 0.0)
        p = min(protocol["start_pressure"] + protocol["rate"] * rising, protocol["end_pressure"])
        return p / (rho_f * G_EARTH)

    motion = read_csv(os.path.join(OUT, f"structure_{structure['name']}.csv"))
    if not motion:
        fail("the structure's record is empty")
    first = motion[0]
    q0 = (first["orientation_w"], first["orientation_x"], first["orientation_y"], first["orientation_z"])
    pressure = by_time(read_csv(os.path.join(OUT, "probe_toe_p_excess.csv")), "p_excess")
    porosity = by_time(read_csv(os.path.join(OUT, "probe_toe_eps_f.csv")), "eps_f")
    rows = []
    for r in motion:
        t = r["time"]
        angle, tilt = quaternion_angle((r["orientation_w"], r["orientation_x"], r["orientation_y"], r["orientation_z"]), q0)
        row = {"time": t, "head": head(t), "settlement": (first["z"] - r["z"]) * scale, "tilt": tilt, "rotation": angle}
        key = min(pressure, key=lambda k: abs(k - t)) if pressure else None
        if key is not None and abs(key - t) < 1e-6:
            p, n = pressure[key], porosity[key][-1]
            i = (p[-2] - p[-1]) / (rho_f * g_model * dz)
            row.update({"gradient": i, "porosity": n})
        rows.append(row)
    # The toe's pore pressure swings from record to record as the grains vibrate at 100 g (the
    # gradient's sign flips between records 0.01 s apart): the safety factor is taken from the
    # gradient's and the porosity's running means over SMOOTHING seconds about each record.
    with_toe = [r for r in rows if "gradient" in r]
    for r in with_toe:
        near = [e for e in with_toe if abs(e["time"] - r["time"]) <= 0.5 * SMOOTHING + 1e-9]
        i = sum(e["gradient"] for e in near) / len(near)
        n = sum(e["porosity"] for e in near) / len(near)
        i_c = (rho_s / rho_f - 1.0) * (1.0 - n)
        r.update({"mean_gradient": i, "critical_gradient": i_c, "safety_factor": i_c / i if i > 0 else math.inf})
    columns = ["time", "head", "settlement", "tilt", "rotation", "gradient", "mean_gradient", "porosity", "critical_gradient",
               "safety_factor"]
    with open(os.path.join(OUT, "levee.csv"), "w") as f:
        f.write("time [s],head [m],settlement [m],tilt [deg],rotation [deg],gradient [1],mean_gradient [1],porosity [1],"
                "critical_gradient [1],safety_factor [1]\n")
        for r in rows:
            f.write(",".join(repr(r.get(c, math.nan)) for c in columns) + "\n")

    # The events, by the criteria of the docstring.
    settled_at = failed_at = math.nan
    for k, r in enumerate(rows):
        if math.isnan(failed_at) and (r["settlement"] > FAILED_SETTLEMENT or abs(r["tilt"]) > FAILED_TILT):
            failed_at = r["head"]
        if not math.isnan(settled_at) or r["time"] < SEATING + SETTLING_WINDOW:
            continue
        earlier = [e for e in rows[:k] if e["time"] >= SEATING and r["time"] - e["time"] <= SETTLING_WINDOW + 1e-9]
        if earlier and r["settlement"] - earlier[0]["settlement"] > SETTLING_STEP:
            settled_at = r["head"]
    # The toe is judged from the rise's start (after the hold at the first head, the seed's steady
    # state: before it the bed's last settling pumps the pore water) to the failure.
    rise = protocol.get("ramp_after", 0.0)
    judged = [r for r in rows if "safety_factor" in r and r["time"] >= rise - 1e-9 and (math.isnan(failed_at) or r["head"] <= failed_at)]
    initial_critical = judged[0]["critical_gradient"] if judged else math.nan
    smallest_safety = min((r["safety_factor"] for r in judged), default=math.nan)
    last = rows[-1]
    checks = [
        Check("first significant settlement, head", settled_at, 2.6, f"{SOURCE}, Fig. 15 (t = 1.6 s)", "relative", 0.15, "m"),
        Check("failure, head", failed_at, 4.1, f"{SOURCE}, Figs. 14-15 (just after 3 s)", "relative", 0.15, "m"),
        Check("initial critical gradient at the toe", initial_critical, 0.919, f"{SOURCE}, Fig. 16a", "relative", 0.15),
        Check("smallest safety factor against piping at the toe", smallest_safety, 1.9, f"{SOURCE}, Fig. 16b (at H = 4.0 m)",
              "relative", 0.15),
    ]
    notes = [f"The run reached t = {last['time']:g} s (H = {last['head']:.2f} m), the structure settled "
             f"{last['settlement']:.3f} m and tilted {last['tilt']:.2f} deg (prototype).",
             f"Criteria: significant settlement {SETTLING_STEP} m within {SETTLING_WINDOW} s (after {SEATING} s); failure "
             f"settlement {FAILED_SETTLEMENT} m or tilt {FAILED_TILT} deg.",
             "Differences from the seed: the head's rate (its reported heads and times, not its stated 100 Pa/s), the "
             "grading's classes, the structure's 5,473 spheres inside its box (the seed's 5,764 on its faces), the divided "
             "void fraction (the seed counts a sphere in the cell of its centre); the rest as its Table 1 "
             "(examples/levee_piping_100g.toml lists them)."]
    if summary:
        notes.append(f"Run: {summary}")
    code = write_summary(OUT, "Levee piping under a rigid structure at 100 g (seed 002)", checks, notes)

    pyplot = plotting()
    if pyplot is not None:
        heads = [r["head"] for r in rows]
        figure, axes = pyplot.subplots(2, 1, figsize=(7, 7), sharex=True)
        axes[0].plot(heads, [r["settlement"] for r in rows])
        axes[0].set_ylabel("settlement [m, prototype]")
        axes[1].plot(heads, [r["tilt"] for r in rows])
        axes[1].set_ylabel("tilt about y [deg]")
        axes[1].set_xlabel("upstream head difference H [m]")
        for axis in axes:
            for h, label in ((2.6, "seed: first settlement"), (4.1, "seed: failure")):
                axis.axvline(h, color="grey", linestyle=":", label=label)
        axes[0].legend()
        figure.tight_layout()
        figure.savefig(os.path.join(OUT, "settlement.png"), dpi=120)
        with_toe = [r for r in rows if "safety_factor" in r]
        figure, axis = pyplot.subplots(figsize=(7, 4.5))
        axis.plot([r["head"] for r in with_toe], [r["mean_gradient"] for r in with_toe], label="i at the toe (0.1 s mean)")
        axis.plot([r["head"] for r in with_toe], [r["critical_gradient"] for r in with_toe], label="i_c = (G_s - 1)(1 - n)")
        axis.plot([r["head"] for r in with_toe], [min(r["safety_factor"], 10.0) for r in with_toe], label="safety factor (at most 10)")
        axis.axhline(1.9, color="grey", linestyle=":", label="seed: smallest safety factor 1.9")
        axis.axhline(0.919, color="grey", linestyle="--", label="seed: initial i_c 0.919")
        axis.set_xlabel("upstream head difference H [m]")
        axis.legend()
        figure.tight_layout()
        figure.savefig(os.path.join(OUT, "safety.png"), dpi=120)
    return code


if __name__ == "__main__":
    sys.exit(main())
