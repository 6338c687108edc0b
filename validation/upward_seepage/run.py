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
  out/energy_budget.csv           CFD-DEM's energy budget per pressure step (energy_budget() below)
  out/energy.png                  that budget against the gradient, and the particles' kinetic
                                  energies through the run (the paper's Figs. 8 and 9)
and exits 1 when a check fails. Seed 003 reports i_c = 1.47 (its experiment 1.16), heave 5.1% at
i = 1.26, K about 0.0068 m/s and a coordination number falling from about 9.4 to 4.1 at i_c; and
for the energy (its section 5.2): 50-60% of the fluid's input energy lost below i_c, the
particles' kinetic energy under 1% of the input, rotational kinetic energy dominating before
fluidization and translational after. The scene must have [dem] energy_budget = true and an
[[output.monitors]] entry on the inlet patch (the example has both).

Variants (--variant, each in its own out/<variant>/; the default, "column", in out/):
  walls   the same column with the box's sides as frictional walls instead of periodic (the
          spheres meet the sand's own material there, the two-fluid model's solids no-slip),
          and the steps carried on to 500 Pa (i = 3.2): seed 003 found fluidization later with
          walls, above i = 1.89. Checked: each engine's bed holds past the periodic column's
          critical gradient (out/<engine>/protocol.csv of a "column" run) and fails within the
          steps; the paper's 1.89 reported beside (its column is 16 mm wide, ours 8 mm).
  paper   the paper's column: 16 x 16 mm, 32 mm of sand under 16 mm of water, 4 x 4 x 12 cells,
          the steps' pressures doubled (the same gradients), about 15,000 spheres: some hours.

Usage:
  python3 validation/upward_seepage/run.py [--scene FILE] [--engines cfd-dem,tfm]
                                           [--variant column|walls|paper] [--no-run]
QUICKSAND=path runs another build; --no-run only summarises the runs already in out/.
"""
import argparse
import csv
import math
import os
import re
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from verdicts import Check, plotting, read_csv, run_logged, seconds, substitute, summary_line, write_summary  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCENE = os.path.join(ROOT, "examples", "upward_seepage_column.toml")
QUICKSAND = os.environ.get("QUICKSAND", os.path.join(ROOT, "build", "quicksand"))
OUT = os.path.join(HERE, "out")


def variant_text(text, variant):
    """The scene text of a variant of the example column (see the module's doc)."""
    if variant == "walls":
        text = substitute(text, r'^periodic = \["x", "y"\].*$', 'periodic = []                     # the sides are walls', "periodic sides")
        text = substitute(text, r'^solids = "free-slip".*$', 'solids = "no-slip"                # frictional walls', "[walls] solids")
        text = substitute(text, r'^pressures = \[(.*)\]', r'pressures = [\1, 320.0, 360.0, 400.0, 450.0, 500.0]', "protocol pressures")
    elif variant == "paper":
        text = substitute(text, r'^length = \[0.008, 0.008, 0.024\]', 'length = [0.016, 0.016, 0.048]', "domain length")
        text = substitute(text, r'^cells = \[2, 2, 6\]', 'cells = [4, 4, 12]', "mesh cells")
        text = substitute(text, r'^max = \[0.008, 0.008, 0.016\]\neps_s', 'max = [0.016, 0.016, 0.032]\neps_s', "the sand region")
        text = substitute(text, r'^from = \[0.004, 0.004, 0.0\]', 'from = [0.008, 0.008, 0.0]', "the probe's start")
        text = substitute(text, r'^to = \[0.004, 0.004, 0.024\]', 'to = [0.008, 0.008, 0.048]', "the probe's end")
        text = substitute(text, r'^points = 25', 'points = 49', "the probe's points")
        text = substitute(text, r'^max = \[0.008, 0.008, 0.008\]', 'max = [0.016, 0.016, 0.016]', "the lower region")
        text = substitute(text, r'^min = \[0.0, 0.0, 0.008\]\nmax = \[0.008, 0.008, 0.016\]',
                          'min = [0.0, 0.0, 0.016]\nmax = [0.016, 0.016, 0.032]', "the upper region")
        match = re.search(r'^pressures = \[(.*)\]', text, flags=re.M)
        if not match:
            sys.exit("--variant paper: the scene has no protocol pressures")
        doubled = ", ".join(f"{2 * float(p):.1f}" for p in match.group(1).split(","))
        text = text[:match.start()] + f"pressures = [{doubled}]" + text[match.end():]
    return text


def run(engine, scene_file, variant):
    directory = os.path.join(OUT, engine)
    text = variant_text(open(scene_file).read(), variant)
    text = re.sub(r'\ndirectory = "[^"]*"', f'\ndirectory = "{directory}"', text)
    scene = os.path.join(OUT, f"scene_{engine}.toml")
    os.makedirs(OUT, exist_ok=True)
    with open(scene, "w") as f:
        f.write(text)
    run_logged([QUICKSAND, "run", scene, "--model", engine, "--overwrite"], OUT, engine)


def in_step(rows, record):
    """The rows of a CSV written during a protocol step: time in (time_start, time_end]."""
    return [r for r in rows if record["time_start"] < r["time"] <= record["time_end"] * (1 + 1e-12)]


def energy_budget(directory, scene):
    """CFD-DEM's energy budget per pressure step, from protocol.csv (the DEM's sums at each step's
    end), dem.csv (the kinetic energies every dem.monitor_every) and the inlet's monitor.

    input       the fluid's input energy: the hydraulic work of the excess pressure, the inlet's
                p_k (the outlet's is zero) times the volume that came in during the step, the sum
                over the fluid steps of p_k Q dt (Q the inlet monitor's fluid_volume_flow at each
                step's end). Per unit volume this is seed 003's Eq. 17, rho_f g i L, and summed over
                the steps its Eq. 18 (with the volume of each step made explicit). The hydrostatic
                part of the pressure lifts the water through the column and is not counted.
    fluid_work  the DEM's work_fluid: the coupling force (drag and -V grad p) on the particles;
    buoyancy    its hydrostatic part, -rho_f V g on each particle, whose work is exactly
                -(rho_f/rho_s) work_gravity for one solid density: paid by the water's weight as
                the particles rise, not by the input;
    seepage     fluid_work - buoyancy: the drag's and the excess pressure gradient's work, the part
                of the input that reaches the particles;
    dissipated  the contacts' dissipation (normal dashpots, tangential, rolling);
    loss        (input - seepage - fluid_kinetic_change) / input: what the fluid's input neither
                passes on to the particles nor keeps as the water's kinetic energy; it is spent
                in the fluid, by the drag on the flow through the pores. fluid_kinetic_change is
                an estimate: 0.5 rho_f (v/n)^2 over the bed's pores and 0.5 rho_f v^2 over the
                water above it, v the discharge velocity at the step's end, n the bed's porosity.
    """
    protocol = read_csv(os.path.join(directory, "protocol.csv"))
    dem = read_csv(os.path.join(directory, "dem.csv"))
    inflow_files = [f for f in os.listdir(directory) if f.startswith("monitor_") and f.endswith(".csv")]
    inlet = scene["protocol"]["patch"]
    monitors = [m["name"] for m in scene["output"].get("monitors", []) if m["patch"] == inlet]
    if not monitors or f"monitor_{monitors[0]}.csv" not in inflow_files:
        sys.exit(f"the scene needs an [[output.monitors]] entry on the inlet patch {inlet!r} for the input energy")
    inflow = read_csv(os.path.join(directory, f"monitor_{monitors[0]}.csv"))
    if "work_fluid" not in protocol[0]:
        sys.exit("the scene needs [dem] energy_budget = true for the energy budget")
    rho_f = scene["fluid"]["density"]
    rho_s = scene["solids"][0]["density"]
    gravity = abs(scene["domain"].get("gravity", [0.0, 0.0, -9.81])[-1])  # |g|, as the gradient's definition takes it
    width, depth, height = scene["domain"]["length"]
    area = width * depth
    fluid_kinetic_before = 0.0  # the water at rest at t = 0
    keys = ["work_gravity", "work_fluid", "dissipation_normal_damping", "dissipation_tangential", "dissipation_rolling",
            "energy_balance_residual", "elastic_energy_normal", "elastic_energy_tangential"]
    before = {k: 0.0 for k in keys}
    # The stored energy at t = 0 is dem.csv's first row; the sums start from zero there.
    before["elastic_energy_normal"] = dem[0]["elastic_energy_normal"]
    before["elastic_energy_tangential"] = dem[0]["elastic_energy_tangential"]
    budget = []
    last_time = 0.0
    for record in protocol:
        volume = 0.0
        for q in in_step(inflow, record):
            volume += q["fluid_volume_flow"] * (q["time"] - last_time)
            last_time = q["time"]
        change = {k: record[k] - before[k] for k in keys}
        before = {k: record[k] for k in keys}
        samples = in_step(dem, record)
        translational = [r["kinetic_energy_translational"] for r in samples]
        rotational = [r["kinetic_energy_rotational"] for r in samples]
        energy_in = record["pressure"] * volume
        buoyancy = -(rho_f / rho_s) * change["work_gravity"]
        seepage = change["work_fluid"] - buoyancy
        dissipated = change["dissipation_normal_damping"] + change["dissipation_tangential"] + change["dissipation_rolling"]
        # Seed 003's fluid kinetic energy read as its Eq. 21 with the step's discharged volume:
        # 0.5 rho_f U_f^2 V, U_f = v / n the mean pore velocity at the step's end.
        pore_velocity = record["discharge_velocity"] / record["porosity"]
        # The bed's height from the gradient's definition i = p / (rho_f g h0) and the heave.
        bed = record["pressure"] / (rho_f * gravity * record["gradient"]) * (1 + record["heave"])
        fluid_kinetic = 0.5 * rho_f * (pore_velocity**2 * record["porosity"] * area * bed +
                                       record["discharge_velocity"]**2 * area * max(height - bed, 0.0))
        fluid_kinetic_change = fluid_kinetic - fluid_kinetic_before
        fluid_kinetic_before = fluid_kinetic
        budget.append({
            "step": int(record["step"]), "pressure": record["pressure"], "gradient": record["gradient"],
            "failed": bool(record["failed"]), "time_end": record["time_end"], "volume_in": volume,
            "input": energy_in, "fluid_work": change["work_fluid"], "buoyancy": buoyancy, "seepage": seepage,
            "gravity": change["work_gravity"], "dissipated": dissipated,
            "stored_change": change["elastic_energy_normal"] + change["elastic_energy_tangential"],
            "residual": change["energy_balance_residual"],
            "residual_share": abs(change["energy_balance_residual"]) / (abs(change["work_gravity"]) + abs(change["work_fluid"])),
            "kinetic_translational_end": record["kinetic_energy_translational"],
            "kinetic_rotational_end": record["kinetic_energy_rotational"],
            "kinetic_peak": max(t + r for t, r in zip(translational, rotational)),
            "rotational_above": sum(r > t for t, r in zip(translational, rotational)) / len(samples),
            "samples": len(samples),
            "loss": (energy_in - seepage - fluid_kinetic_change) / energy_in,
            "fluid_kinetic_change": fluid_kinetic_change,
            "paper_fluid_kinetic": 0.5 * rho_f * pore_velocity**2 * volume,
        })
    return budget, dem


def balance_tolerance(scene, dem, log_path):
    """The DEM balance's tolerance: its residual is the springs' integrator error, of order
    (pi dt / t_c)^2 / 8 of the energy through them (tests/dem/test_energy_budget.cpp), t_c Hertz's
    contact time 2.87 (m*^2/(R* E*^2 v))^(1/5) of two of the smallest grains meeting at the
    fastest speed of the run (the shortest contacts), dt the run's DEM step."""
    solid = scene["solids"][0]
    d = solid.get("size_distribution", {}).get("sieve_diameters", [solid["diameter"]])[0]
    E, nu = solid["dem"]["youngs_modulus"], solid["dem"]["poisson_ratio"]
    mass = solid["density"] * math.pi / 6 * d**3
    m_eff, r_eff, e_eff = mass / 2, d / 4, E / (2 * (1 - nu**2))
    v = max(r["fastest_speed"] for r in dem)
    contact_time = 2.87 * (m_eff**2 / (r_eff * e_eff**2 * v)) ** 0.2
    text = open(log_path).read() if os.path.exists(log_path) else ""
    found = re.findall(r"DEM steps of ([0-9.eE+-]+) s", text)
    if not found:
        return float("nan"), float("nan"), contact_time
    dt = float(found[-1])
    return (math.pi * dt / contact_time) ** 2 / 8, dt, contact_time


def energy_checks(budget, scene, dem):
    """The energy figures of seed 003 against the CFD-DEM run's budget: checks, and the notes."""
    checks, notes = [], []
    held = [b for b in budget if not b["failed"]]
    failed = [b for b in budget if b["failed"]]
    tolerance, dt, contact_time = balance_tolerance(scene, dem, os.path.join(OUT, "cfd-dem.log"))
    source = (f"the DEM balance's integrator error (pi dt/t_c)^2/8, dt = {dt:.3g} s, t_c = {contact_time:.3g} s: Hertz's "
              "for the smallest grains at the run's fastest speed")
    worst = max(budget, key=lambda b: b["residual_share"])
    checks.append(Check("cfd-dem: DEM energy balance, largest |residual| over a step / (|work_gravity| + |work_fluid|)",
                        worst["residual_share"], tolerance, source, "at most"))
    if held:
        share = max(b["kinetic_peak"] / b["input"] for b in held)
        checks.append(Check("cfd-dem: particle kinetic energy below i_c, largest peak over a held step / the step's input",
                            share, 0.01, "seed 003 section 5.2.1 and conclusions: under 1% of the input", "at most"))
        samples = sum(b["samples"] for b in held)
        above = sum(b["rotational_above"] * b["samples"] for b in held) / samples
        checks.append(Check("cfd-dem: before fluidization (held steps), share of dem.csv samples with rotational above "
                            "translational kinetic energy", above, 0.5,
                            "seed 003 Fig. 9, physics.md S6: rotational dominating before fluidization", "at least"))
        lost = sum(b["input"] - b["seepage"] - b["fluid_kinetic_change"] for b in held) / sum(b["input"] for b in held)
        checks.append(Check("cfd-dem: energy lost below i_c, share of the held steps' input neither passed to the particles nor "
                            "kept as the water's kinetic energy", lost, 0.55,
                            "seed 003 section 5.2.1: 'about 50 to 60%', its input minus the fluid's and the particles' "
                            "kinetic energies (its Eqs. 16-22); not the same quantity (see the notes), reported", "reported"))
    if failed:
        f = failed[0]
        checks.append(Check("cfd-dem: fluidizing (the failed step), share of samples with translational above rotational",
                            1 - f["rotational_above"], 0.5, "seed 003 Fig. 9: translational dominating during fluidization",
                            "at least"))
    columns = ["step", "i", "input [J]", "seepage work [J]", "buoyancy work [J]", "gravity work [J]", "contacts dissipated [J]",
               "stored change [J]", "peak KE / input", "KE trans / rot at end [J]", "rot. above trans.", "fluid KE change / input",
               "loss", "residual share"]
    table = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for b in budget:
        table.append("| " + " | ".join([
            str(b["step"]) + (" (failed)" if b["failed"] else ""), f"{b['gradient']:.3f}", f"{b['input']:.3g}",
            f"{b['seepage']:.3g} ({100 * b['seepage'] / b['input']:.2g}%)", f"{b['buoyancy']:.3g}", f"{b['gravity']:.3g}",
            f"{b['dissipated']:.3g} ({100 * b['dissipated'] / b['input']:.2g}%)", f"{b['stored_change']:.3g}",
            f"{b['kinetic_peak'] / b['input']:.2g}", f"{b['kinetic_translational_end']:.2g} / {b['kinetic_rotational_end']:.2g}",
            f"{100 * b['rotational_above']:.0f}%", f"{b['fluid_kinetic_change'] / b['input']:.1e}", f"{100 * b['loss']:.2f}%",
            f"{b['residual_share']:.1e}"]) + " |")
    paper = max(b["paper_fluid_kinetic"] / b["input"] for b in held) if held else float("nan")
    notes += ["## CFD-DEM's energy budget per pressure step", ""] + table + ["",
              "input: the inlet's excess pressure times the volume that came in during the step (seed 003's Eq. 17-18, "
              "rho_f g i L per unit volume). seepage work: the fluid's work on the particles less buoyancy's, "
              "-(rho_f/rho_s) times gravity's (the buoyancy is paid by the water's weight as the bed rises, not by the "
              "input). contacts dissipated: normal dashpots, tangential contacts and rolling resistance. stored change: "
              "the contacts' elastic energy, which the rising bed releases. peak KE: the largest translational plus "
              "rotational kinetic energy of the dem.csv samples in the step. rot. above trans.: the share of those "
              "samples in which the rotational kinetic energy is the larger. fluid KE change: the water's kinetic "
              "energy at the step's end less at its start, estimated from the discharge (energy_budget()). loss: 1 - "
              "(seepage work + fluid KE change) / input. residual share: the DEM balance's residual over the step against |gravity work| + "
              "|fluid work|.",
              "",
              "**What quicksand's loss is, and the paper's.** quicksand computes the work the fluid does on the particles "
              "(summed over the DEM's steps) and the hydraulic work done on the fluid; what the fluid neither passes on "
              "nor keeps as the water's kinetic energy is spent in it by the drag of the flow through the pores, and with "
              "the bed at rest that is nearly all of it (the particles' energy changes only as far as they move). Seed 003 defines its loss as the input less the "
              "kinetic energies of the fluid and of the particles (its Eq. 16 with Eqs. 19-22), the fluid's computed "
              "'with respect to the actual volume of fluid flow' in each step, and reads 50-60% off its Fig. 8. In steady "
              "seepage the fluid's kinetic energy does not grow, so no budget that closes can put 40-50% of the input "
              "into it; read as 0.5 rho_f U_f^2 times the step's discharged volume (U_f = v/n), Eq. 21 gives at most "
              f"{100 * paper:.2g}% of the input here, a loss of {100 * (1 - paper):.2f}% by the paper's own sum. The two "
              "figures are reported side by side without a verdict.", ""]
    return checks, notes


def plot_energy(pyplot, budget, dem):
    figure, (left, right) = pyplot.subplots(1, 2, figsize=(11, 4.2))
    gradient = [b["gradient"] for b in budget]
    for key, label, style in [("input", "fluid's input (hydraulic work)", "o-"), ("seepage", "seepage work on the particles", "s-"),
                              ("dissipated", "contacts' dissipation", "^-")]:
        left.plot(gradient, [b[key] for b in budget], style, label=label)
    left.plot(gradient, [b["kinetic_peak"] for b in budget], "v-", label="peak particle kinetic energy")
    left.plot(gradient, [b["kinetic_translational_end"] for b in budget], "x:", label="translational KE at the step's end")
    left.plot(gradient, [b["kinetic_rotational_end"] for b in budget], "+:", label="rotational KE at the step's end")
    left.set_yscale("log")
    left.set_xlabel("hydraulic gradient i")
    left.set_ylabel("energy per pressure step [J]")
    left.legend(fontsize=7)
    left.set_title("CFD-DEM energy budget per step", fontsize=9)
    time_ = [r["time"] for r in dem]
    right.plot(time_, [max(r["kinetic_energy_translational"], 1e-30) for r in dem], lw=0.8, label="translational")
    right.plot(time_, [max(r["kinetic_energy_rotational"], 1e-30) for r in dem], lw=0.8, label="rotational")
    for b in budget:  # the pressure steps' ends
        right.axvline(b["time_end"], color="grey", lw=0.5, ls=":")
    right.set_yscale("log")
    right.set_ylim(bottom=1e-17)
    right.set_xlabel("time [s]")
    right.set_ylabel("particle kinetic energy [J]")
    right.legend(fontsize=8)
    right.set_title("the particles' kinetic energy (seed 003 Fig. 9); dotted: the steps' ends", fontsize=9)
    figure.tight_layout()
    figure.savefig(os.path.join(OUT, "energy.png"), dpi=120)


def main():
    global OUT
    parser = argparse.ArgumentParser()
    parser.add_argument("--scene", default=SCENE)
    parser.add_argument("--engines", default="cfd-dem,tfm")
    parser.add_argument("--variant", choices=["column", "walls", "paper"], default="column")
    parser.add_argument("--no-run", action="store_true")
    args = parser.parse_args()
    engines = args.engines.split(",")
    column_out = OUT
    if args.variant != "column":
        OUT = os.path.join(OUT, args.variant)
    if not args.no_run:
        for engine in engines:
            run(engine, args.scene, args.variant)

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
        if failed:
            failed_step[e] = int(failed[0]["step"])
        if args.variant == "walls":
            # The walls' friction carries part of the bed's weight, so the bed outlasts the
            # periodic column: judged against that column's run where there is one.
            periodic = os.path.join(column_out, e, "protocol.csv")
            periodic_failed = [r for r in read_csv(periodic) if r["failed"]] if os.path.exists(periodic) else []
            if periodic_failed:
                # A bed that failed at the first step held no gradient at all.
                checks.append(Check(f"{e}: last step held with walls, gradient", held[-1]["gradient"] if held else 0.0,
                                    periodic_failed[0]["gradient"],
                                    "the periodic column's critical gradient (out/" + e + "/protocol.csv of this script's column run)",
                                    "at least"))
            else:
                # Without the periodic column's failure the walls' claim cannot be judged: a failed check, not a pass.
                checks.append(Check(f"{e}: a periodic column run that failed, to judge the walls against", 0.0, 1.0,
                                    f"{periodic} (run the script without --variant first)", "absolute"))
            if not failed:
                checks.append(Check(f"{e}: the walled bed failed within the protocol", 0.0, 1.0, "the protocol's steps to i = 3.2", "absolute"))
            checks.append(Check(f"{e}: critical gradient with walls against the paper's", failed[0]["gradient"] if failed else float("nan"),
                                1.89, "seed 003: fluidization above i = 1.89 with stiff frictional walls, in its 16 mm column "
                                "(ours 8 mm, where the walls carry more of the bed), reported", "reported"))
        else:
            if held:
                checks.append(Check(f"{e}: last step held, gradient", held[-1]["gradient"], i_terzaghi, terzaghi_source, "at most"))
            if failed:
                checks.append(Check(f"{e}: first step failed, gradient", failed[0]["gradient"], i_terzaghi, terzaghi_source, "at least"))
            else:
                checks.append(Check(f"{e}: the bed failed within the protocol", 0.0, 1.0, "the protocol's steps pass Terzaghi's i_c", "absolute"))
            # The paper's column: 16 mm wide, 12,309 spheres, its own packing.
            matched = "at the paper's column size, packed by our settling" if args.variant == "paper" else \
                "not at matched settings (its column is 16 mm wide and packed by its own settling)"
            checks.append(Check(f"{e}: critical gradient against the paper's", failed[0]["gradient"] if failed else float("nan"), 1.47,
                                f"seed 003 (LIGGGHTS + OpenFOAM): {matched}, reported", "reported"))
        darcy = [r for r in held if r["settled"]]
        if darcy:
            conductivity = sum(r["discharge_velocity"] / r["gradient"] for r in darcy) / len(darcy)
            checks.append(Check(f"{e}: hydraulic conductivity K over the settled steps", conductivity, 0.0068,
                                "seed 003's K; its sand and packing are another column's, reported", "reported", unit="m/s"))
        notes.append(f"- {e}: Terzaghi's i_c = {i_terzaghi:.3g} at n = {n0:.4f}; run {seconds(OUT, e):.0f} s; {summary_line(OUT, e)}")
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

    budget, dem_rows = None, None
    if "cfd-dem" in steps:
        with open(os.path.join(OUT, "scene_cfd-dem.toml") if os.path.exists(os.path.join(OUT, "scene_cfd-dem.toml")) else args.scene, "rb") as f:
            scene = tomllib.load(f)
        budget, dem_rows = energy_budget(os.path.join(OUT, "cfd-dem"), scene)
        energy, energy_notes = energy_checks(budget, scene, dem_rows)
        checks += energy
        notes += energy_notes
        # The columns with their units, as quicksand's own CSVs name them.
        units = {"pressure": "Pa", "time_end": "s", "volume_in": "m3", "samples": "1", "step": "1", "failed": "1"}
        joules = {"input", "fluid_work", "buoyancy", "seepage", "gravity", "dissipated", "stored_change", "residual",
                  "kinetic_translational_end", "kinetic_rotational_end", "kinetic_peak", "fluid_kinetic_change",
                  "paper_fluid_kinetic"}
        with open(os.path.join(OUT, "energy_budget.csv"), "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow([f"{k} [{'J' if k in joules else units.get(k, '1')}]" for k in budget[0]])
            writer.writerows([[int(v) if isinstance(v, bool) else v for v in b.values()] for b in budget])

    pyplot = plotting()
    if pyplot is not None and budget:
        plot_energy(pyplot, budget, dem_rows)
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
