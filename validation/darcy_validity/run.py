#!/usr/bin/env python3
"""Darcy's law and where it ends, in a permeameter of uniform spheres (seed 000, S1), both engines.

Seed 000 (PFC3D arrays of uniform spheres, porosity 0.26-0.476, water mu = 1e-3 Pa s): for
spheres below 1 mm Darcy's law holds up to a hydraulic gradient of at least 1; for 1 and 2 mm it
departs below i = 1, at a particle Reynolds number R_p = rho_f d v / mu_f of about 1 to 4.

The permeameter: a periodic column 6 d wide of spheres of one diameter d (0.5, 1 and 2 mm), a bed
18 d deep settled by quicksand's packer (friction 0 for a dense packing, 0.5 for a loose one)
on a screen, 6 d of water above, fluid cells of 3 d. The flow is upwards, driven by an excess
pressure of i rho_f g 18 d at the screen (a pressure inflow that keeps the spheres); the spheres
are 4000 kg/m3, so that the bed stays put up to i = 1 (Terzaghi's i_c = 3 (1 - n), about 1.9),
which the flow through a bed at rest does not depend on: the seed's confined sample under a
constant hydraulic gradient. One 0.1 s run per gradient (0.01 to 1), each from the same
packing; a bed switched onto the flow rearranges for about 0.05 s, so the discharge is the
screen's mean after 0.08 s.

CFD-DEM with Ergun's drag and the smooth void fraction. The two-fluid model runs the same column,
its bed at the CFD-DEM bed's porosity balanced against its buoyant weight.

Checks (verdicts.py):
  * each run, both engines, in the mean of its field outputs after 0.08 s: on each face between
    two cell layers inside the bed, the flux relative to the spheres eps_f (u_f - u_s) against
    Ergun's for the face's gradient and porosity (the two cells' excess pressures and mean
    porosity),
        i = 150 mu (1-n)^2 / (rho g d^2 n^3) v + 1.75 (1-n) / (g d n^3) v^2
    (Ergun 1952; physics.md section 3): the largest difference at most 3% for CFD-DEM and 0.5%
    for the two-fluid model (a nearly uniform bed: the solver's tolerance). CFD-DEM's 3% is an
    estimate of its coupling's own error, not of the face's interpolation (the mean porosity of
    two layers 0.009 apart errs by 0.15% in Ergun's viscous term, whose second derivative over
    itself is 150 at n = 0.36): each sphere's drag is taken at the fluid fraction of its own
    cells, and the third of a layer's spheres that straddle a face of 3 d cells feel up to half
    of the 10% by which the viscous term differs between the two layers, about 1.7% on the
    layer, the rest left to the cells' variation across the column;
  * the seed's claims, from the CFD-DEM runs, with K = v / i, v the screen's discharge less the
    bed's creep (a loose packing's spheres settle at up to some 1e-5 m/s, which is the whole
    seepage at i = 0.01), i over the bed's own height (twice its spheres' centroid), and Darcy's K from a least-squares fit of 1/K = a + b v over the
    five gradients (Forchheimer, i = a v + b v^2; seed 004 fits the same), K_Darcy = 1/a:
    for d = 0.5 mm, K at i = 1 at least 95% of K_Darcy (Darcy holds to i = 1); for d = 1 and
    2 mm, below 95% (it departs below i = 1), and R_p where the fit's K is 5% below K_Darcy,
    R_p = rho_f d / mu_f x 0.05/0.95 x a/b, between 1 and 4.
Usage: python3 validation/darcy_validity/run.py [--no-run]
Writes out/<run>/, out/darcy.csv, out/summary.csv, out/summary.md and out/darcy.png; exits 1
when a check fails.
"""
import argparse
import csv
import math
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

RHO_F, MU_F, RHO_S, G = 1000.0, 1.0e-3, 4000.0, 9.81
DIAMETERS = [0.5e-3, 1.0e-3, 2.0e-3]
PACKINGS = {"dense": 0.0, "loose": 0.5}  # the packer's friction coefficient
GRADIENTS = [0.01, 0.05, 0.2, 0.5, 1.0]
WIDTH, BED, WATER = 6, 18, 6  # in diameters; cells 3 diameters each way
END = 0.1                     # [s] a bed switched onto the flow comes to rest within about 0.05 s
AVERAGE_AFTER = 0.08          # [s] the discharge and the fields are averaged over the samples after this
FIELDS_EVERY = 0.005          # [s] five field outputs to average
DEPARTURE = 0.05              # K this far below Darcy's (its value as v -> 0): Darcy no longer holds


def scene(d, packing, gradient, directory, model, tfm_porosity=None):
    width, bed, height = WIDTH * d, BED * d, (BED + WATER) * d
    if model == "tfm":
        initial = f'''[initial]
bed_state = "equilibrium"
[[initial.regions]]
name = "bed"
min = [0.0, 0.0, 0.0]
max = [{width!r}, {width!r}, {bed!r}]
eps_s = [{1.0 - tfm_porosity!r}]'''
        packing_closure = f"packing = \"constant\"\neps_star = {tfm_porosity + 0.01!r}"
    else:
        initial = f'''[initial]
[[initial.regions]]
name = "bed"
min = [0.0, 0.0, 0.0]
max = [{width!r}, {width!r}, {bed!r}]
eps_s = [0.6]'''
        packing_closure = 'packing = "constant"\neps_star = 0.39'
    return f'''title = "Darcy validity (seed 000 S1): d = {d * 1e3:g} mm, {packing}, i = {gradient:g}"
model = "{model}"
[domain]
dimension = 3
length = [{width!r}, {width!r}, {height!r}]
periodic = ["x", "y"]
[mesh]
cells = [2, 2, {(BED + WATER) // 3}]
[fluid]
density = {RHO_F}
viscosity = {MU_F}
[[solids]]
name = "spheres"
diameter = {d!r}
density = {RHO_S}
restitution = 0.6
friction_angle = 30.0
[solids.dem]
youngs_modulus = 8.0e6
poisson_ratio = 0.3
friction_coefficient = 0.5
rolling_friction = 0.1
[closures]
drag = "ergun"
contact = "hertz-mindlin"
rolling_resistance = "constant-directional-torque"
friction = "schaeffer"
{packing_closure}
{initial}
[walls]
fluid = "free-slip"
solids = "free-slip"
[[boundaries]]
name = "screen"
type = "pressure-inflow"
side = "z-"
pressure = {gradient * RHO_F * G * bed!r}
pressure_reference = "excess"
solids_pass = false
[[boundaries]]
name = "top"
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
fields_every = {FIELDS_EVERY}
fields = ["eps_f", "p_excess", "u_f", "u_s"]
[[output.monitors]]
name = "screen"
patch = "screen"
every = 0.0
[dem]
monitor_every = 1.0e-3
void_fraction = "smooth"
[dem.packing]
file = "{os.path.join(OUT, f'packing_{d * 1e3:g}mm_{packing}.txt')}"
friction = {PACKINGS[packing]}
rest_energy = 1.0e-6
max_time = 3.0
'''


def ergun_gradient(n, v, d):
    """Ergun's hydraulic gradient for a discharge velocity v through a bed of porosity n (physics.md section 3)."""
    return 150.0 * MU_F * (1 - n) ** 2 / (RHO_F * G * d * d * n ** 3) * v + 1.75 * (1 - n) / (G * d * n ** 3) * v * v


def ergun_velocity(n, i, d):
    """The discharge velocity whose Ergun gradient is i: the positive root of the quadratic."""
    a = 150.0 * MU_F * (1 - n) ** 2 / (RHO_F * G * d * d * n ** 3)
    b = 1.75 * (1 - n) / (G * d * n ** 3)
    return 2.0 * i / (a + math.sqrt(a * a + 4.0 * b * i))


def run(name, text, model):
    path = os.path.join(OUT, f"{name}.toml")
    with open(path, "w") as f:
        f.write(text)
    result = subprocess.run([QUICKSAND, "run", path, "--overwrite", "--quiet"], capture_output=True, text=True)
    with open(os.path.join(OUT, f"{name}.log"), "w") as f:
        f.write(result.stdout + result.stderr)
    if result.returncode != 0:
        print(f"{name} ({model}) failed with exit {result.returncode}:\n{result.stderr}", file=sys.stderr)
        sys.exit(2)


def discharge(directory, area):
    """The mean discharge velocity through the screen over the settled samples [m/s]."""
    rows = [r for r in read_csv(os.path.join(directory, "monitor_screen.csv")) if r["time"] >= AVERAGE_AFTER]
    return sum(r["fluid_volume_flow"] for r in rows) / len(rows) / area


def averaged_fields(directory):
    """The field outputs after AVERAGE_AFTER, averaged: z nodes, and per cell (z, y, x) eps_f and
    p_excess, per z-face (z, y, x) u_f and u_s. A snapshot alone carries the pressure's answer to
    the spheres' last moves, as large as a whole layer's seepage drop at i = 0.01 in 2 mm spheres."""
    import h5py
    sums, count, z_nodes = None, 0, None
    for f in sorted(f for f in os.listdir(directory) if re.fullmatch(r"fields_\d{6}\.h5", f)):
        with h5py.File(os.path.join(directory, f), "r") as h5:
            if float(h5.attrs["time"]) < AVERAGE_AFTER - 1e-9:
                continue
            z_nodes = h5["/grid/z_nodes"][:]
            arrays = [h5[f"/fields/{name}"][:] for name in ("eps_f", "p_excess", "u_f_z_zface", "u_s_spheres_z_zface")]
        sums = arrays if sums is None else [a + b for a, b in zip(sums, arrays)]
        count += 1
    if count == 0:
        sys.exit(f"{directory}: no field output after {AVERAGE_AFTER} s")
    return (z_nodes, *[a / count for a in sums])


BED_LAYERS = BED // 3  # the cell layers of the bed region; the last holds the bed's top
INTERIOR_FACES = range(2, BED_LAYERS - 1)  # z-faces between two layers inside the bed, off the screen's and the top's layers


def local_ergun_departure(fields, d):
    """In the averaged fields, on each interior z-face of each column of cells: the relative
    flux eps_f (u_f - u_s) against Ergun's velocity for the face's gradient (the two cells'
    excess pressures over their centres' distance) and porosity (the two cells' mean). The drag
    law relates the pressure gradient to the slip, so the bed's slow creep (a loose bed's spheres
    settle at some 1e-5 m/s) is no error here. The largest relative difference."""
    z_nodes, eps_f, p, u_f, u_s = fields
    centres = [(z_nodes[k] + z_nodes[k + 1]) / 2 for k in range(len(z_nodes) - 1)]
    worst = 0.0
    for face in INTERIOR_FACES:
        below, above = face - 1, face
        for j in range(eps_f.shape[1]):
            for i in range(eps_f.shape[2]):
                gradient = (p[below, j, i] - p[above, j, i]) / (centres[above] - centres[below]) / (RHO_F * G)
                porosity = 0.5 * (eps_f[below, j, i] + eps_f[above, j, i])
                flux = porosity * (u_f[face, j, i] - u_s[face, j, i])
                reference = math.copysign(ergun_velocity(porosity, abs(gradient), d), gradient)
                worst = max(worst, abs(flux - reference) / abs(reference))
    return worst


AT_REST = 0.01  # a bed whose spheres move by more than this fraction of the flux is not a fixed bed


def bed_motion(fields):
    """The fastest solids velocity on the bed's interior z-faces over the slowest flux relative
    to them, in the averaged fields: how far the bed is from the fixed bed Ergun describes."""
    _, eps_f, _, u_f, u_s = fields
    fastest = max(abs(float(u_s[face].max())) for face in INTERIOR_FACES)
    fastest = max(fastest, max(abs(float(u_s[face].min())) for face in INTERIOR_FACES))
    slowest = min(float(abs(0.5 * (eps_f[face - 1] + eps_f[face]) * (u_f[face] - u_s[face])).min()) for face in INTERIOR_FACES)
    return fastest / slowest


def ergun_check(name, fields, d, tolerance):
    """The local Ergun check of a run (local_ergun_departure), or, where its bed was not at rest,
    the same figure reported with the bed's motion."""
    departure, motion = local_ergun_departure(fields, d), bed_motion(fields)
    source = "Ergun 1952 in head-loss form (physics.md section 3), at each interior face's gradient and porosity"
    if motion > AT_REST:
        return Check(name, departure, float("nan"),
                     f"not judged: the bed was moving, its fastest solids velocity {100 * motion:.2g}% of the flux (a fixed bed at most "
                     f"{100 * AT_REST:g}%)", "reported")
    return Check(name, departure, tolerance, source + f"; the bed's motion {100 * motion:.2g}% of the flux", "at most")


def creep(fields):
    """The mean solids velocity on the bed's interior z-faces in the averaged fields [m/s]."""
    _, _, _, _, u_s = fields
    faces = [u_s[face].mean() for face in INTERIOR_FACES]
    return sum(faces) / len(faces)


def forchheimer_fit(points):
    """Least squares of 1/K = a + b v over the runs (i = a v + b v^2, Forchheimer; seed 004's
    fit): Darcy's K is 1/a, and K falls DEPARTURE below it where b v / a = DEPARTURE / (1 - DEPARTURE)."""
    vs = [v for _, v, _ in points]
    ys = [1.0 / k for _, _, k in points]
    n = len(vs)
    mean_v, mean_y = sum(vs) / n, sum(ys) / n
    b = sum((v - mean_v) * (y - mean_y) for v, y in zip(vs, ys)) / sum((v - mean_v) ** 2 for v in vs)
    a = mean_y - b * mean_v
    worst = max(abs(a + b * v - y) / y for v, y in zip(vs, ys))
    return a, b, worst


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--no-run", action="store_true")
    args = parser.parse_args()
    os.makedirs(OUT, exist_ok=True)
    checks, table, curves = [], [], {}
    for d in DIAMETERS:
        for packing in PACKINGS:
            label = f"{d * 1e3:g} mm, {packing}"
            area = (WIDTH * d) ** 2
            points = []
            for gradient in GRADIENTS:
                name = f"cfd-dem-{d * 1e3:g}mm-{packing}-i{gradient:g}"
                directory = os.path.join(OUT, name)
                if not args.no_run:
                    print(f"running CFD-DEM, {label}, i = {gradient:g}", flush=True)
                    run(name, scene(d, packing, gradient, directory, "cfd-dem"), "cfd-dem")
                bed = read_csv(os.path.join(directory, "dem.csv"))[-1]
                height, porosity = bed["bed_height"], bed["porosity"]
                fields = averaged_fields(directory)
                # The flux through the bed relative to its spheres: the screen's discharge (the spheres
                # rest on it) less the bed's creep (eps_f u_f + eps_s u_s is the same on every face).
                bed_creep = creep(fields)
                v = discharge(directory, area) - bed_creep
                i = gradient * BED * d / height  # the excess pressure at the screen over the bed's own height
                points.append((i, v, v / i))
                table.append([d, packing, "cfd-dem", gradient, i, porosity, v, v / i, RHO_F * d * v / MU_F, bed["kinetic_energy_translational"],
                              bed_creep])
                checks.append(ergun_check(f"cfd-dem {label}, i = {gradient:g}: flux against Ergun's in the bed's cells", fields, d, 0.03))
                # The two-fluid model: the same column, its bed at the CFD-DEM bed's porosity on the
                # bed region's whole cells, balanced against its buoyant weight.
                name = f"tfm-{d * 1e3:g}mm-{packing}-i{gradient:g}"
                directory = os.path.join(OUT, name)
                if not args.no_run:
                    run(name, scene(d, packing, gradient, directory, "tfm", tfm_porosity=round(porosity, 4)), "tfm")
                fields = averaged_fields(directory)
                v_tfm = discharge(directory, area)
                table.append([d, packing, "tfm", gradient, gradient, round(porosity, 4), v_tfm, v_tfm / gradient, RHO_F * d * v_tfm / MU_F,
                              float("nan"), creep(fields)])
                checks.append(ergun_check(f"tfm {label}, i = {gradient:g}: flux against Ergun's in the bed's cells", fields, d, 0.005))
            a, b, worst = forchheimer_fit(points)
            k_darcy = 1.0 / a
            curves[label] = (d, points, k_darcy)
            checks.append(Check(f"cfd-dem {label}: Forchheimer fit 1/K = a + b v, largest residual", worst, float("nan"),
                                "least squares over the five gradients", "reported"))
            ratio = points[-1][2] / k_darcy
            if d < 1e-3:
                checks.append(Check(f"cfd-dem {label}: K at i = 1 over Darcy's K", ratio, 1 - DEPARTURE,
                                    "seed 000: below 1 mm Darcy's law holds up to i = 1", "at least"))
            else:
                checks.append(Check(f"cfd-dem {label}: K at i = 1 over Darcy's K", ratio, 1 - DEPARTURE,
                                    "seed 000: for 1 and 2 mm spheres Darcy's law departs below i = 1", "at most"))
                departure_v = DEPARTURE / (1 - DEPARTURE) * a / b
                checks.append(Check(f"cfd-dem {label}: R_p where K falls {100 * DEPARTURE:g}% below Darcy's", RHO_F * d * departure_v / MU_F,
                                    2.5, "seed 000: the departure at R_p of about 1 to 4", "absolute", 1.5))
    with open(os.path.join(OUT, "darcy.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["diameter [m]", "packing", "engine", "nominal gradient", "gradient over the bed", "porosity",
                         "flux through the bed [m/s]", "K [m/s]", "R_p", "kinetic energy at the end [J]", "creep [m/s]"])
        writer.writerows(table)
    notes = [f"Uniform spheres of d = 0.5, 1 and 2 mm in a periodic column {WIDTH} d wide, bed {BED} d under {WATER} d of water, "
             f"cells of 3 d, void fraction \"smooth\", Ergun's drag, fluid dt 1e-4 s, {END:g} s a run, the discharge averaged "
             f"after {AVERAGE_AFTER:g} s. Solids of 4000 kg/m3 so that the bed holds at i = 1 (Terzaghi's i_c = 3 (1 - n)); "
             "the flow through a bed at rest does not depend on it.",
             "Differs from the seed: PFC3D's own coupled fluid scheme and regular arrays of porosity 0.26-0.476; here random packings "
             "(porosity in darcy.csv) and Ergun's law, whose departure from Darcy at R_p = 150 (1 - n) / 1.75 x 5% / 95% is the one compared."]
    code = write_summary(OUT, "Darcy validity in a permeameter of uniform spheres (seed 000, S1)", checks, notes)
    pyplot = plotting()
    if pyplot is not None:
        fig, ax = pyplot.subplots(figsize=(6, 4.5))
        for label, (d, points, k_darcy) in curves.items():
            ax.plot([RHO_F * d * v / MU_F for _, v, _ in points], [k / k_darcy for _, _, k in points], "o-", label=label)
        ax.axhline(1 - DEPARTURE, color="k", ls=":", lw=0.8, label=f"{100 * DEPARTURE:g}% below Darcy")
        ax.axvspan(1, 4, color="0.9", label="seed 000: departure at R_p 1-4")
        ax.set_xscale("log")
        ax.set_xlabel("R_p = rho_f d v / mu_f")
        ax.set_ylabel("K / Darcy's K (the Forchheimer fit's 1/a)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(OUT, "darcy.png"), dpi=120)
    return code


if __name__ == "__main__":
    sys.exit(main())
