#!/usr/bin/env python3
"""Effective stress in a sand column at rest and under upward seepage (seed 000, S2), both engines.

A periodic 8 x 8 mm column of sand (0.6-1.4 mm, the seed's sizes where it runs in minutes), 24 mm
deep under 8 mm of water, on a screen, with the inlet's excess pressure first zero (hydrostatic)
and then i rho_f g h with i = 0.1 (upward seepage). Terzaghi's effective stress at depth z below
the bed's top is
    sigma'_zz(z) = (gamma' - i gamma_w) z,   gamma' = (1 - n)(rho_s - rho_f) g,  gamma_w = rho_f g
(seed 000 section 2; physics.md S2), n the bed's porosity. CFD-DEM measures sigma'_zz in four
layers of the bed (the spheres' contact stress, Christoffersen et al. 1981, averaged over the
samples after the flow has settled); the two-fluid model's solids pressure p_s is read at the
same depths (its Schaeffer pressure carries the bed's buoyant weight less the seepage force).

Checks (verdicts.py): each layer's sigma'_zz against Terzaghi's at the layer's mid-depth within
5% (the seed's claim; the layer average of a linear profile is its mid-depth value), for each
engine and each of the two states; the top layer, where the bed's surface is ragged at the
grain scale, is reported only.

Usage: python3 validation/effective_stress/run.py [--no-run]
Writes out/cfd-dem-<state>/, out/tfm-<state>/, out/summary.csv, out/summary.md and
out/effective_stress.png; exits 1 when a check fails. About a minute on one core.
"""
import argparse
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from verdicts import Check, plotting, read_csv, write_summary  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
QUICKSAND = os.environ.get("QUICKSAND", os.path.join(ROOT, "build", "quicksand"))
OUT = os.path.join(HERE, "out")

RHO_F, RHO_S, G = 1000.0, 2650.0, 9.81
BED, WATER = 0.024, 0.008            # [m]
LAYERS = [(0.0, 0.006), (0.006, 0.012), (0.012, 0.018), (0.018, 0.024)]  # [m] the top one is reported
GRADIENT = 0.1
SETTLED_AFTER = 0.03                 # [s] samples after this time are averaged
END = 0.06                           # [s]


def scene(directory, excess_pressure):
    regions = "".join(f"""
[[dem.measurement_regions]]
name = "layer{k}"
min = [0.0, 0.0, {lo}]
max = [0.008, 0.008, {hi}]
""" for k, (lo, hi) in enumerate(LAYERS))
    return f"""title = "Effective stress in a column, seed 000 S2"
model = "cfd-dem"
[domain]
dimension = 3
length = [0.008, 0.008, {BED + WATER}]
periodic = ["x", "y"]
[mesh]
cells = [2, 2, 8]
[fluid]
density = {RHO_F}
viscosity = 1.0e-3
[[solids]]
name = "sand"
diameter = 1.0e-3
density = {RHO_S}
restitution = 0.6
friction_angle = 30.0
[solids.size_distribution]
sieve_diameters = [0.6e-3, 1.0e-3, 1.4e-3]
mass_fractions = [0.5, 0.5]
[solids.dem]
youngs_modulus = 8.0e6
poisson_ratio = 0.3
friction_coefficient = 0.5
rolling_friction = 0.1
[closures]
drag = "di-felice"
contact = "hertz-mindlin"
rolling_resistance = "constant-directional-torque"
friction = "schaeffer"
packing = "constant"
eps_star = 0.39
[initial]
bed_state = "equilibrium"
[[initial.regions]]
name = "sand"
min = [0.0, 0.0, 0.0]
max = [0.008, 0.008, {BED}]
eps_s = [0.62]
[walls]
fluid = "free-slip"
solids = "free-slip"
[[boundaries]]
name = "inlet"
type = "pressure-inflow"
side = "z-"
pressure = {excess_pressure!r}
pressure_reference = "excess"
solids_pass = false
[[boundaries]]
name = "outlet"
type = "pressure-outflow"
side = "z+"
pressure = 0.0
pressure_reference = "gauge"
[time]
end = {END}
dt = 1.0e-4
dt_max = 1.0e-4
[output]
directory = "{directory}"
fields_every = {END}
fields = ["eps_f", "eps_s", "p_excess", "p_s"]
[dem]
monitor_every = 2.0e-3
void_fraction = "divided"
[dem.packing]
file = "{os.path.join(OUT, 'packing.txt')}"
friction = 0.2
rest_energy = 1.0e-7
max_time = 3.0
""" + regions


def run(engine, state, excess):
    directory = os.path.join(OUT, f"{engine}-{state}")
    path = os.path.join(OUT, f"{engine}-{state}.toml")
    with open(path, "w") as f:
        f.write(scene(directory, excess))
    result = subprocess.run([QUICKSAND, "run", path, "--model", engine, "--overwrite", "--quiet"], capture_output=True, text=True)
    with open(os.path.join(OUT, f"{engine}-{state}.log"), "w") as f:
        f.write(result.stdout + result.stderr)
    if result.returncode != 0:
        sys.exit(f"{engine} ({state}) failed with exit {result.returncode}:\n{result.stderr}")
    return directory


def dem_profile(directory):
    """Each layer's sigma'_zz (compression positive), averaged over the settled samples, and the bed's porosity and height."""
    stresses = []
    for k in range(len(LAYERS)):
        rows = [r for r in read_csv(os.path.join(directory, f"region_layer{k}.csv")) if r["time"] >= SETTLED_AFTER]
        stresses.append(sum(r["effective_stress_zz"] for r in rows) / len(rows))
    bed = [r for r in read_csv(os.path.join(directory, "dem.csv")) if r["time"] >= SETTLED_AFTER]
    return stresses, sum(r["porosity"] for r in bed) / len(bed), sum(r["bed_height"] for r in bed) / len(bed)


def tfm_profile(directory):
    """p_s at each layer's mid-depth (the column's cells are uniform across x and y), the bed's porosity."""
    import h5py
    files = sorted(f for f in os.listdir(directory) if re.fullmatch(r"fields_\d{6}\.h5", f))
    with h5py.File(os.path.join(directory, files[-1]), "r") as h5:
        z_nodes = h5["/grid/z_nodes"][:]
        p_s = h5["/fields/p_s_sand"][:, 0, 0]
        eps_f = h5["/fields/eps_f"][:, 0, 0]
    centres = [(z_nodes[k] + z_nodes[k + 1]) / 2 for k in range(len(z_nodes) - 1)]
    def at(z):  # linear between cell centres
        for k in range(len(centres) - 1):
            if centres[k] <= z <= centres[k + 1]:
                w = (z - centres[k]) / (centres[k + 1] - centres[k])
                return (1 - w) * p_s[k] + w * p_s[k + 1]
        return p_s[0] if z < centres[0] else p_s[-1]
    in_bed = [e for z, e in zip(centres, eps_f) if z < BED]
    return [at((lo + hi) / 2) for lo, hi in LAYERS], sum(in_bed) / len(in_bed)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--no-run", action="store_true")
    args = parser.parse_args()
    os.makedirs(OUT, exist_ok=True)
    states = {"hydrostatic": 0.0, "seepage": GRADIENT * RHO_F * G * BED}
    if not args.no_run:
        for state, excess in states.items():
            for engine in ("cfd-dem", "tfm"):
                print(f"running {engine}, {state} (inlet excess {excess:.4g} Pa)", flush=True)
                run(engine, state, excess)

    checks, notes, profiles = [], [], {}
    for state in states:
        i = GRADIENT if state == "seepage" else 0.0
        dem, n_dem, top = dem_profile(os.path.join(OUT, f"cfd-dem-{state}"))
        tfm, n_tfm = tfm_profile(os.path.join(OUT, f"tfm-{state}"))
        for engine, stresses, n, height in (("cfd-dem", dem, n_dem, top), ("tfm", tfm, n_tfm, BED)):
            unit_weight = (1 - n) * (RHO_S - RHO_F) * G - i * RHO_F * G
            references = [unit_weight * (height - (lo + hi) / 2) for lo, hi in LAYERS]
            profiles[(engine, state)] = (stresses, references)
            for k, ((lo, hi), value, reference) in enumerate(zip(LAYERS, stresses, references)):
                top_layer = k == len(LAYERS) - 1
                checks.append(Check(f"{engine}, {state}: sigma'_zz of the layer {1000 * lo:g}-{1000 * hi:g} mm", value, reference,
                                    f"Terzaghi (gamma' - i gamma_w) z at mid-depth, n = {n:.4f}, bed top {1000 * height:.2f} mm "
                                    "(seed 000 section 2)" + ("; the bed's ragged top layer, reported" if top_layer else ""),
                                    "reported" if top_layer else "relative", 0.05, "Pa"))
            notes.append(f"- {engine}, {state}: porosity {n:.4f}, bed top {1000 * height:.2f} mm")

    pyplot = plotting()
    if pyplot is not None:
        figure, axis = pyplot.subplots(figsize=(6, 4.5))
        depths = [1000 * (BED - (lo + hi) / 2) for lo, hi in LAYERS]
        for (engine, state), (stresses, references) in profiles.items():
            style = "o" if engine == "cfd-dem" else "s"
            axis.plot(stresses, depths, style, label=f"{engine}, {state}")
            axis.plot(references, depths, ":", color="grey")
        axis.invert_yaxis()
        axis.set_xlabel("vertical effective stress [Pa]")
        axis.set_ylabel("depth below the bed's top (layer mid-depth) [mm]")
        axis.set_title(f"dotted: Terzaghi, i = 0 and i = {GRADIENT}", fontsize=9)
        axis.legend(fontsize=8)
        figure.tight_layout()
        figure.savefig(os.path.join(OUT, "effective_stress.png"), dpi=120)
    return write_summary(OUT, "Effective stress at rest and under upward seepage (seed 000, S2), both engines", checks, notes)


if __name__ == "__main__":
    sys.exit(main())
