#!/usr/bin/env python3
"""Polydispersity (seed 001, Ibrahim & Meguid 2021, section 4.4, Table 3, Figs. 9-11): a 3 mm
slot jetting water at 3 m/s into beds of three size distributions with one D50 (0.9 mm), four
solid phases each. The paper: PSD2 (narrow, fine) lets the jet through fast in a narrow zone,
PSD1 and PSD3 spread wider and slower, PSD3 widest, and the pressure fields look alike.

Runs examples/polydisperse_psd1_2d.toml, _psd2_2d.toml and _psd3_2d.toml (or --scenes), one
after the other, to --end with field outputs at every --time, and measures from the fields at
each time:
  * the mobilised zone: the cells connected to the slot whose porosity exceeds their own at
    t = 0 by MOBILISED_MARGIN; its width at set heights, its largest width and area, its flank
    angle (a line fit of each edge against height), its largest porosity;
  * the jet on the slot's centreline: its height (the top of the mobilised cells from the slot
    up), its front speed (height / t) and the fluid's vertical velocity at set heights;
  * the excess pore pressure: its largest value, the value at the slot, and the relative L2
    difference of the fields between each pair of scenes.
Writes validation/polydispersity/out/:
  <scene>/, <scene>.toml, <scene>.log   each run, its scene and its summary line
  measures.csv                          the measures, one row per scene and time
  summary.csv, summary.md               the paper's claims as checks (verdicts.py), the
                                        measures in brief and the notes below them
  porosity.png, pressure.png            each scene (columns) at each time (rows), one colour
                                        scale per figure (pressure: per row), the mobilised zone
                                        outlined and its fitted flanks drawn
  profiles.png                          the centreline fluid velocity and the zone's width
                                        against height, each scene, at each time
Claims are judged only at times within the paper's snapshots (0.5-1.1 s for the zone and the
jet, Figs. 9-10; 0.3-1.5 s for the pressure, Fig. 11); at other times the same rows are
"reported", with their values. Exits 1 when a judged claim fails, 2 when a run or an input fails.

Cost: about 6,000 wall seconds per simulated second per scene on one core with the scenes'
coupled iteration on multigrid (8,000-20,000 with anderson; 0.02 s: 2-4 minutes each; the
paper's 1.1 s: about 2 hours each, one after the other).

Usage:
  python3 validation/polydispersity/run.py [--scenes A.toml,B.toml] [--times 0.5,0.8,1.1]
                                           [--end SECONDS] [--no-run] [--resume]
--end defaults to the last time; --no-run measures the runs already in out/; --resume continues
each run from its checkpoint (a killed run of hours loses at most a field interval). QUICKSAND=path
runs another build.
"""
import argparse
import csv
import math
import os
import re
import subprocess
import sys
import time
import tomllib
from collections import deque
from itertools import combinations

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from verdicts import Check, checkpoint_time, plotting, write_summary  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
OUT = os.path.join(HERE, "out")
SCENES = [os.path.join(ROOT, "examples", f"polydisperse_psd{n}_2d.toml") for n in (1, 2, 3)]
QUICKSAND = os.environ.get("QUICKSAND", os.path.join(ROOT, "build", "quicksand"))  # another build: QUICKSAND=path
PAPER = "Ibrahim & Meguid 2021 (seed 001)"

PAPER_TIMES = (0.5, 0.8, 1.1)  # Figs. 9 and 10, porosity and water velocity
ZONE_SPAN = (0.5, 1.1)  # the zone and jet claims are judged at times within Figs. 9-10's snapshots
PRESSURE_SPAN = (0.3, 1.5)  # and the pressure claim within Fig. 11's (0.3, 0.5, 1.5 s)

# A cell is mobilised when its porosity exceeds its own at t = 0 by this much. The beds start
# at 0.401-0.405, so the cut lies at 0.42 or more, above the scenes' eps_star (0.41): a
# mobilised cell is looser than the packing at which the frictional stress switches off.
MOBILISED_MARGIN = 0.02
HEIGHTS_MM = (10, 25, 50, 100, 150, 200, 250)  # heights above the slot for widths and speeds
# An ordering is resolved only when it exceeds the mesh's step: one column at the slot (1 mm)
# for widths, one row (5 mm) for the jet's height.
COLUMN_MM = 1.0
ROW_MM = 5.0
JET_SPEED_HEIGHT_MM = 150  # one of HEIGHTS_MM: where the jets' fluid velocities are compared, half the bed's height


def fail(message):
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def label(scene_file):
    """PSD1, PSD2, PSD3 from the scene's file name; the file's stem otherwise."""
    stem = os.path.splitext(os.path.basename(scene_file))[0]
    found = re.search(r"psd(\d)", stem, re.IGNORECASE)
    return f"PSD{found.group(1)}" if found else stem


def output_interval(times):
    """The longest fields_every of which every requested time is a multiple (to 1 us)."""
    micro = [round(t * 1e6) for t in times]
    every = 0
    for m in micro:
        every = math.gcd(every, m)
    return every / 1e6


def scene_text(scene_file, directory, fields_every):
    """The scene with its output going to directory every fields_every."""
    text = open(scene_file).read()
    text = re.sub(r'(?m)^directory = "[^"]*"', f'directory = "{directory}"', text)
    if re.search(r"(?m)^fields_every = ", text):
        text = re.sub(r"(?m)^fields_every = [^\n#]*", f"fields_every = {fields_every!r} ", text)
    else:
        text = re.sub(r'(?m)^(directory = "[^"]*")', rf"\1\nfields_every = {fields_every!r}", text)
    return text


def sauter_diameter(scene):
    """The bed's Sauter mean diameter d32 = sum(eps_s) / sum(eps_s / d) [m], from the scene's
    solids and its first initial region: the diameter of Kozeny-Carman's permeability."""
    diameters = [s["diameter"] for s in scene["solids"]]
    fractions = scene["initial"]["regions"][0]["eps_s"]
    return sum(fractions) / sum(e / d for e, d in zip(fractions, diameters))


def slot_range(scene):
    """The x range of the inflow patch on the bottom (the slot)."""
    for patch in scene.get("boundaries", []):
        if patch.get("side") == "y-" and patch.get("type", "").endswith("inflow") and "x_range" in patch:
            return tuple(patch["x_range"])
    fail("the scene has no inflow patch with an x_range on y- (the slot)")


def run_scene(scene_file, directory, end, resume):
    """Runs the scene to end; returns its summary line. With resume, a run that left a
    checkpoint goes on from it (a run at its end already is not run again), so that runs of
    hours survive a kill; its log gets the new part appended."""
    at = checkpoint_time(directory) if resume else None
    if at is not None and at >= end * (1 - 1e-9):
        print(f"{scene_file}: its checkpoint is at {at:g} s, the end; not run again", flush=True)
        return run_summary(scene_file)
    if at is not None:
        command = [QUICKSAND, "run", scene_file, "--restart", "--end", repr(end), "--quiet"]
    else:
        command = [QUICKSAND, "run", scene_file, "--end", repr(end), "--overwrite", "--quiet"]
    print(" ".join(command) + (f"   (from its checkpoint at {at:g} s)" if at is not None else ""), flush=True)
    started = time.time()
    result = subprocess.run(command, capture_output=True, text=True)
    log = result.stdout + result.stderr
    with open(os.path.splitext(scene_file)[0] + ".log", "a" if at is not None else "w") as f:
        f.write(log)
    if result.returncode != 0:
        print(log, file=sys.stderr)
        fail(f"{scene_file} failed (exit {result.returncode}) after {time.time() - started:.0f} s")
    line = next((l for l in reversed(result.stdout.splitlines()) if l.startswith("summary:")), "")
    print(line or f"done in {time.time() - started:.0f} s", flush=True)
    return line


def run_summary(scene_file):
    """The summary line of the scene's last run (its .log), or ""."""
    log = os.path.splitext(scene_file)[0] + ".log"
    if not os.path.exists(log):
        return ""
    return next((l for l in reversed(open(log).read().splitlines()) if l.startswith("summary:")), "")


class Fields:
    """The field output of one run at one time: porosity, excess pressure, the fluid's vertical
    velocity on the y-faces, and the mesh."""

    def __init__(self, path):
        with h5py.File(path, "r") as f:
            self.time = float(f.attrs["time"])
            self.x = f["grid/x_nodes"][:]
            self.y = f["grid/y_nodes"][:]
            self.eps_f = f["fields/eps_f"][:]  # [row (y), column (x)]
            self.p_excess = f["fields/p_excess"][:]
            self.u_f_y_faces = f["fields/u_f_y_yface"][:]  # [y-face, column]
        self.areas = np.outer(np.diff(self.y), np.diff(self.x))

    def column(self, x):
        """The column whose cell holds x."""
        return int(np.clip(np.searchsorted(self.x, x) - 1, 0, len(self.x) - 2))

    def row(self, height):
        """The row whose cell holds the height, or None above the mesh."""
        if height >= self.y[-1]:
            return None
        return int(np.searchsorted(self.y, height, side="right") - 1)


def output_files(directory):
    """{time: path} of the run's field outputs."""
    if not os.path.isdir(directory):
        fail(f"no run in {directory} (run without --no-run first)")
    files = {}
    for name in sorted(os.listdir(directory)):
        if re.fullmatch(r"fields_\d+\.h5", name):
            with h5py.File(os.path.join(directory, name), "r") as f:
                files[float(f.attrs["time"])] = os.path.join(directory, name)
    if not files:
        fail(f"no field outputs in {directory}")
    return files


def fields_at(files, t, directory):
    for time_, path in files.items():
        if abs(time_ - t) <= 1e-6:
            return Fields(path)
    fail(f"{directory} has no field output at t = {t:g} s (it has {', '.join(f'{s:g}' for s in sorted(files))}); "
         "run again with --times including it")


def mobilised_zone(now, start, slot):
    """The mobilised cells connected to the slot: porosity above its t = 0 value by
    MOBILISED_MARGIN, reached from the bottom cells over the slot through cells sharing a face.
    Connected, so that a loose patch elsewhere (the bed's surface) does not count."""
    loose = now.eps_f > start.eps_f + MOBILISED_MARGIN
    centres = 0.5 * (now.x[:-1] + now.x[1:])
    zone = np.zeros_like(loose)
    queue = deque((0, j) for j in np.nonzero((centres > slot[0]) & (centres < slot[1]))[0] if loose[0, j])
    for cell in queue:
        zone[cell] = True
    while queue:
        i, j = queue.popleft()
        for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if 0 <= a < loose.shape[0] and 0 <= b < loose.shape[1] and loose[a, b] and not zone[a, b]:
                zone[a, b] = True
                queue.append((a, b))
    return zone


def row_edges(zone, fields):
    """{row: (left, right)} of the zone's cells in each row it reaches [m]."""
    edges = {}
    for i in range(zone.shape[0]):
        columns = np.nonzero(zone[i])[0]
        if columns.size:
            edges[i] = (fields.x[columns[0]], fields.x[columns[-1] + 1])
    return edges


def flank_angle(edges, fields):
    """The zone's flank angle from the vertical [deg], positive when the zone widens upward: the
    mean of its two edges' slopes from a least-squares line through the edge of each row against
    the row's height (three rows at least)."""
    if len(edges) < 3:
        return float("nan")
    rows = sorted(edges)
    heights = 0.5 * (fields.y[rows] + fields.y[np.array(rows) + 1])
    left = np.polyfit(heights, [edges[i][0] for i in rows], 1)[0]
    right = np.polyfit(heights, [edges[i][1] for i in rows], 1)[0]
    return 0.5 * (math.degrees(math.atan(right)) + math.degrees(math.atan(-left)))


def jet_height(zone, centre, fields):
    """The top of the mobilised cells from the slot up the centreline column [m]."""
    column = zone[:, centre]
    rows = column.size if column.all() else int(np.argmin(column))  # the first cell not mobilised
    return float(fields.y[rows])


def solids_volume(fields):
    """The solids' volume in the box per metre [m2]: the bed heaves out of the box's top."""
    return float((fields.areas * (1.0 - fields.eps_f)).sum())


def measure(now, start, slot):
    """The measures of one run at one time, and the zone (for the plots)."""
    zone = mobilised_zone(now, start, slot)
    edges = row_edges(zone, now)
    centre = now.column(0.5 * (slot[0] + slot[1]))
    height = jet_height(zone, centre, now)
    m = {"time": now.time, "jet height [mm]": 1e3 * height,
         "jet front speed [m/s]": height / now.time if now.time > 0 else float("nan")}
    for h in HEIGHTS_MM:
        m[f"u_f_y at {h} mm [m/s]"] = float(np.interp(h * 1e-3, now.y, now.u_f_y_faces[:, centre]))
    for h in HEIGHTS_MM:
        i = now.row(h * 1e-3)
        m[f"width at {h} mm [mm]"] = 1e3 * (edges[i][1] - edges[i][0]) if i in edges else 0.0
    widths = {i: r - l for i, (l, r) in edges.items()}
    widest = max(widths, key=widths.get) if widths else None
    m["largest width [mm]"] = 1e3 * widths[widest] if widths else 0.0
    m["height of largest width [mm]"] = 1e3 * 0.5 * (now.y[widest] + now.y[widest + 1]) if widths else float("nan")
    m["zone top [mm]"] = 1e3 * now.y[max(edges) + 1] if edges else 0.0
    m["zone area [cm2]"] = 1e4 * float(now.areas[zone].sum())
    m["flank angle [deg]"] = flank_angle(edges, now)
    m["largest porosity in zone"] = float(now.eps_f[zone].max()) if zone.any() else float("nan")
    m["solids in the box, change since t = 0 [%]"] = 100.0 * (solids_volume(now) / solids_volume(start) - 1.0)
    m["largest excess pressure [kPa]"] = 1e-3 * float(now.p_excess.max())
    m["excess pressure at the slot [kPa]"] = 1e-3 * float(now.p_excess[0, centre])
    return m, zone, edges


def relative_difference(a, b):
    """||p_a - p_b|| / mean(||p_a||, ||p_b||), area-weighted L2 norms over the mesh."""
    if a.p_excess.shape != b.p_excess.shape:
        return float("nan")
    norm = lambda p: math.sqrt(float((a.areas * p * p).sum()))  # noqa: E731
    mean = 0.5 * (norm(a.p_excess) + norm(b.p_excess))
    return norm(a.p_excess - b.p_excess) / mean if mean > 0 else 0.0


def alike_tolerance(d32_a, d32_b):
    """Half the relative L2 difference that the permeability alone would make: through a bed
    that stays put a fixed inflow's excess pressure goes as 1/k, Kozeny-Carman's k as d32^2, so
    the fields differ by the ratio r = (d32_b / d32_a)^2, a relative difference of 2|r - 1|/(r + 1).
    Below half of it the fields are nearer to alike than to permeability-scaled."""
    r = (d32_b / d32_a) ** 2
    return 0.5 * 2.0 * abs(r - 1.0) / (r + 1.0)


def within(t, span):
    return span[0] - 1e-9 <= t <= span[1] + 1e-9


def zone_checks(t, m, top_mm):
    """The paper's orderings of the zone's width and of the jet at time t, where the three
    distributions were run ({label: measures}; top_mm: the bed's surface above the slot)."""
    judged = within(t, ZONE_SPAN)
    early = (f"; not judged: t = {t:g} s lies outside Figs. 9-10's snapshots "
             f"({ZONE_SPAN[0]:g}-{ZONE_SPAN[1]:g} s), before the jet crosses the bed")
    wide = f"{PAPER} Fig. 9: PSD2 a narrow zone, PSD1 and PSD3 a wider lateral spread, PSD3 the widest; " \
           f"largest width, the difference at least one {COLUMN_MM:g} mm column"
    ahead = f"{PAPER} Figs. 9-10: PSD2's jet propagates fast, PSD1's and PSD3's slower; jet height " \
            f"(front speed x t), the difference at least one {ROW_MM:g} mm row"
    faster = f"{PAPER} Fig. 10: PSD2's jet fast, PSD1's and PSD3's slower; the ratio of the centreline fluid " \
             f"velocities at {JET_SPEED_HEIGHT_MM} mm, half the bed's height (the paper gives no size for the difference)"
    speed = f"u_f_y at {JET_SPEED_HEIGHT_MM} mm [m/s]"
    checks = []
    for wider, narrower in (("PSD1", "PSD2"), ("PSD3", "PSD2"), ("PSD3", "PSD1")):
        if wider in m and narrower in m:
            checks.append(Check(f"t = {t:g} s: {wider}'s zone wider than {narrower}'s (width difference)",
                                m[wider]["largest width [mm]"] - m[narrower]["largest width [mm]"], COLUMN_MM,
                                wide + ("" if judged else early), "at least" if judged else "reported", unit="mm"))
    for slower in ("PSD1", "PSD3"):
        if slower in m and "PSD2" in m:
            heights = (m["PSD2"]["jet height [mm]"], m[slower]["jet height [mm]"])
            through = min(heights) >= top_mm - 1e-6  # both at the surface: the front no longer tells them apart
            why = early if not judged else ("; not judged: both jets have crossed the bed" if through else "")
            checks.append(Check(f"t = {t:g} s: PSD2's jet ahead of {slower}'s (height difference)",
                                heights[0] - heights[1], ROW_MM, ahead + why,
                                "at least" if judged and not through else "reported", unit="mm"))
            ratio = m["PSD2"][speed] / m[slower][speed] if m[slower][speed] > 0 else float("nan")
            checks.append(Check(f"t = {t:g} s: PSD2's jet faster than {slower}'s (centreline fluid velocity ratio)",
                                ratio, 1.0, faster + ("" if judged else early), "at least" if judged else "reported"))
    return checks


def pressure_checks(t, fields, d32):
    """The excess pressure fields alike: each pair's relative L2 difference at time t."""
    judged = within(t, PRESSURE_SPAN)
    why = "" if judged else (f"; not judged: t = {t:g} s lies outside Fig. 11's snapshots "
                             f"({PRESSURE_SPAN[0]:g}-{PRESSURE_SPAN[1]:g} s)")
    checks = []
    for a, b in combinations(fields, 2):
        checks.append(Check(
            f"t = {t:g} s: excess pressure fields of {a} and {b} alike (relative L2 difference)",
            relative_difference(fields[a], fields[b]), alike_tolerance(d32[a], d32[b]),
            f"{PAPER} Fig. 11: no major differences between the pressure fields; at most half the difference "
            f"Kozeny-Carman's permeabilities would make (d32 {1e3 * d32[a]:.3f} and {1e3 * d32[b]:.3f} mm)" + why,
            "at most" if judged else "reported"))
    return checks


def write_measures(path, rows):
    names = ["scene"] + [k for k in rows[0][1]]
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(names)
        for scene, m in rows:
            writer.writerow([scene] + [f"{m[k]:.6g}" for k in names[1:]])


def measures_table(rows):
    """The measures in brief, as markdown lines for summary.md."""
    columns = ["jet height [mm]", "jet front speed [m/s]", "u_f_y at 25 mm [m/s]", "u_f_y at 150 mm [m/s]",
               "width at 10 mm [mm]", "width at 25 mm [mm]", "largest width [mm]", "zone area [cm2]",
               "flank angle [deg]", "largest porosity in zone", "largest excess pressure [kPa]",
               "solids in the box, change since t = 0 [%]"]
    lines = ["| scene | t [s] | " + " | ".join(columns) + " |", "|---" * (len(columns) + 2) + "|"]
    for scene, m in rows:
        lines.append(f"| {scene} | {m['time']:g} | " + " | ".join(f"{m[c]:.3g}" for c in columns) + " |")
    return lines


def view(zones, fields, centre):
    """The part of the box the plots show: the zones with room around them (all of it once a
    zone spans most of the bed)."""
    any_fields = next(iter(fields.values()))
    x, y = any_fields.x, any_fields.y
    half, top = 0.0, 0.0
    for zone in zones.values():
        rows, columns = np.nonzero(zone)
        if rows.size:
            half = max(half, abs(x[columns.min()] - centre), abs(x[columns.max() + 1] - centre))
            top = max(top, y[rows.max() + 1])
    half = min(max(3.0 * half, 0.03), 0.5 * (x[-1] - x[0]))
    top = min(max(2.0 * top, 0.06), y[-1])
    return (centre - half, centre + half), (y[0], top)


def draw_zone(ax, edges, fields):
    """The zone's edges as measured, row by row (a staircase), and the lines fitted to them."""
    rows = sorted(edges)
    if not rows:
        return
    for side in (0, 1):
        x = [1e3 * edges[i][side] for i in rows for _ in (0, 1)]
        y = [1e3 * fields.y[i + k] for i in rows for k in (0, 1)]
        ax.plot(x, y, color="red", lw=0.9)
    ax.plot(1e3 * np.array(edges[rows[-1]]), [1e3 * fields.y[rows[-1] + 1]] * 2, color="red", lw=0.9)
    if len(rows) >= 3:
        heights = 0.5 * (fields.y[rows] + fields.y[np.array(rows) + 1])
        for side in (0, 1):
            fit = np.polyfit(heights, [edges[i][side] for i in rows], 1)
            ax.plot(1e3 * np.polyval(fit, heights), 1e3 * heights, "k--", lw=0.9)


def plot_fields(pyplot, path, quantity, fields, zones, edges, times, labels, centre, shared_per_row):
    """Each scene (columns) at each time (rows): porosity or excess pressure [kPa], the
    mobilised zone outlined and its fitted flanks drawn."""
    xlim, ylim = view(zones, fields, centre)
    fig, axes = pyplot.subplots(len(times), len(labels), figsize=(max(3.6 * len(labels), 7.0), 2.9 * len(times)),
                                squeeze=False, constrained_layout=True)
    value = (lambda f: f.eps_f) if quantity == "porosity" else (lambda f: 1e-3 * f.p_excess)
    everything = [value(fields[(s, t)]) for s in labels for t in times]
    for r, t in enumerate(times):
        scale = [value(fields[(s, t)]) for s in labels] if shared_per_row else everything
        low, high = min(v.min() for v in scale), max(v.max() for v in scale)
        for c, s in enumerate(labels):
            ax, f = axes[r][c], fields[(s, t)]
            image = ax.pcolormesh(1e3 * f.x, 1e3 * f.y, value(f), vmin=low, vmax=high,
                                  cmap="viridis" if quantity == "porosity" else "YlGnBu")
            draw_zone(ax, edges[(s, t)], f)
            ax.set_xlim(1e3 * xlim[0], 1e3 * xlim[1])
            ax.set_ylim(1e3 * ylim[0], 1e3 * ylim[1])
            ax.set_aspect("equal")
            ax.set_title(f"{s}, t = {t:g} s", fontsize=9)
            if r == len(times) - 1:
                ax.set_xlabel("x [mm]")
            if c == 0:
                ax.set_ylabel("height [mm]")
        if shared_per_row:
            fig.colorbar(image, ax=axes[r].tolist(), shrink=0.9, label="excess pore pressure [kPa]")
    if not shared_per_row:
        fig.colorbar(image, ax=axes.ravel().tolist(), shrink=0.6, label=quantity)
    fig.suptitle(f"{quantity}{' (colour scale per row)' if shared_per_row else ''}\nred: the mobilised zone "
                 f"(porosity above its initial value + {MOBILISED_MARGIN:g}); dashed: its fitted flanks", fontsize=9)
    fig.savefig(path, dpi=110)
    pyplot.close(fig)


def plot_profiles(pyplot, path, fields, zones, edges, times, labels, slots):
    """The centreline fluid velocity and the zone's width against height, each time a column."""
    _, (_, top) = view(zones, fields, 0.5 * sum(slots[labels[0]]))
    fig, axes = pyplot.subplots(2, len(times), figsize=(4.2 * len(times), 7), squeeze=False, constrained_layout=True)
    for c, t in enumerate(times):
        for s in labels:
            f = fields[(s, t)]
            centre = f.column(0.5 * sum(slots[s]))
            axes[0][c].plot(f.u_f_y_faces[:, centre], 1e3 * f.y, label=s)
            rows = sorted(edges[(s, t)])
            heights = 0.5 * (f.y[rows] + f.y[np.array(rows, dtype=int) + 1])
            axes[1][c].plot([1e3 * (edges[(s, t)][i][1] - edges[(s, t)][i][0]) for i in rows], 1e3 * heights, "o-", ms=3, label=s)
        axes[0][c].set_title(f"t = {t:g} s", fontsize=9)
        axes[0][c].set_xlabel("centreline fluid velocity u_f_y [m/s]")
        axes[1][c].set_xlabel("mobilised zone width [mm]")
        for ax in axes[:, c]:
            ax.set_ylim(0.0, 1e3 * top)
            ax.set_ylabel("height above the slot [mm]")
            ax.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    pyplot.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenes", help="comma-separated scene files (default: the three PSD examples)")
    parser.add_argument("--times", default=",".join(f"{t:g}" for t in PAPER_TIMES),
                        help="comma-separated times to measure at [s] (output times of the runs)")
    parser.add_argument("--end", type=float, help="end time of the runs [s] (default: the last time)")
    parser.add_argument("--no-run", action="store_true", help="measure the runs already in out/")
    parser.add_argument("--resume", action="store_true",
                        help="continue each run from its checkpoint in out/ where it has one")
    args = parser.parse_args()
    scene_files = [os.path.abspath(s) for s in args.scenes.split(",")] if args.scenes else SCENES
    for s in scene_files:
        if not os.path.isfile(s):
            fail(f"no such scene file: {s}")
    try:
        times = sorted(float(t) for t in args.times.split(","))
    except ValueError:
        fail(f"--times takes comma-separated numbers, not {args.times!r}")
    if times[0] <= 0:
        fail("--times must be positive")
    end = args.end if args.end is not None else times[-1]
    if end < times[-1] - 1e-9:
        fail(f"--end {end:g} is before the last time {times[-1]:g}")
    labels = [label(s) for s in scene_files]
    if len(set(labels)) != len(labels):
        fail(f"two scenes share a name: {', '.join(labels)}")
    every = output_interval(times)
    os.makedirs(OUT, exist_ok=True)

    scenes, directories, d32, slots, summaries, eps_stars = {}, {}, {}, {}, {}, {}
    for s, name in zip(scene_files, labels):
        stem = os.path.splitext(os.path.basename(s))[0]
        directories[name] = os.path.join(OUT, stem)
        scenes[name] = os.path.join(OUT, f"{stem}.toml")
        try:
            parsed = tomllib.loads(open(s).read())
            d32[name], slots[name] = sauter_diameter(parsed), slot_range(parsed)
            eps_stars[name] = parsed.get("closures", {}).get("eps_star")  # the porosity below which friction acts
        except tomllib.TOMLDecodeError as e:
            fail(f"{s}: {e}")
        except (KeyError, IndexError) as e:
            fail(f"{s}: not a polydisperse bed scene (no solids or initial region: {e})")
        if not args.no_run:
            with open(scenes[name], "w") as f:
                f.write(scene_text(s, directories[name], every))
    for name in labels:
        summaries[name] = run_scene(scenes[name], directories[name], end, args.resume) if not args.no_run else run_summary(scenes[name])

    fields, zones, edges, rows, start_porosity = {}, {}, {}, [], []
    measures = {}  # (label, time) -> measures
    for name in labels:
        files = output_files(directories[name])
        start = fields_at(files, 0.0, directories[name])
        start_porosity += [start.eps_f.min(), start.eps_f.max()]
        for t in times:
            f = fields_at(files, t, directories[name])
            measures[(name, t)], zones[(name, t)], edges[(name, t)] = measure(f, start, slots[name])
            fields[(name, t)] = f
            rows.append((name, measures[(name, t)]))
    rows.sort(key=lambda r: (r[1]["time"], r[0]))
    write_measures(os.path.join(OUT, "measures.csv"), rows)

    checks = []
    for t in times:
        checks += zone_checks(t, {name: measures[(name, t)] for name in labels}, 1e3 * fields[(labels[0], t)].y[-1])
        checks += pressure_checks(t, {name: fields[(name, t)] for name in labels}, d32)
    zone_judged = [f"{t:g}" for t in times if within(t, ZONE_SPAN)]
    pressure_judged = [f"{t:g}" for t in times if within(t, PRESSURE_SPAN)]
    missing = [p for p in ("PSD1", "PSD2", "PSD3") if p not in labels]
    eps_star_text = "".join(sorted({f", against eps_star {e:g}" for e in eps_stars.values() if e is not None}))
    notes = [
        "Judged at: the zone and jet claims at " + (", ".join(zone_judged) + " s" if zone_judged else "no time") +
        f" (the paper's Figs. 9-10 span {ZONE_SPAN[0]:g}-{ZONE_SPAN[1]:g} s); the pressure claim at " +
        (", ".join(pressure_judged) + " s" if pressure_judged else "no time") +
        f" (Fig. 11 spans {PRESSURE_SPAN[0]:g}-{PRESSURE_SPAN[1]:g} s). The other rows are reported with their values: "
        "the paper's claims are about a jet that has crossed the bed, and an ordering at an earlier time is not the paper's claim.",
        "",
        f"Mobilised: a cell connected to the slot whose porosity exceeds its own at t = 0 by {MOBILISED_MARGIN:g} "
        f"(the beds start at {min(start_porosity):.3f}-{max(start_porosity):.3f}, so the cut lies at "
        f"{min(start_porosity) + MOBILISED_MARGIN:.3f} or more{eps_star_text}). Jet height: the top of the mobilised cells "
        "from the slot up the centreline; front speed: that height over t. Widths: the zone's extent across each "
        "5 mm row. Flank angle: from the vertical, positive widening upward, the mean of a line fit of each edge "
        "against height over the zone's rows (three at least). u_f_y: the fluid's (interstitial) vertical velocity "
        "on the centreline, interpolated between y-faces. Every measure per scene and time: measures.csv.",
        "",
    ]
    if missing:
        notes += [f"Not run: {', '.join(missing)}; the claims that need them are left out.", ""]
    notes += [f"Runs: to {end:g} s, fields every {every:g} s. " + "; ".join(
        f"{name}: {re.sub(r'^summary: ', '', summaries[name]) or 'no summary line'}" for name in labels), ""]
    notes += measures_table(rows)
    code = write_summary(OUT, "Polydispersity: PSD1-3 (seed 001, Table 3, Figs. 9-11)", checks, notes)

    pyplot = plotting()
    if pyplot is not None:
        centre = 0.5 * sum(slots[labels[0]])
        plot_fields(pyplot, os.path.join(OUT, "porosity.png"), "porosity", fields, zones, edges, times, labels, centre, False)
        plot_fields(pyplot, os.path.join(OUT, "pressure.png"), "excess pressure", fields, zones, edges, times, labels, centre, True)
        plot_profiles(pyplot, os.path.join(OUT, "profiles.png"), fields, zones, edges, times, labels, slots)
    return code


if __name__ == "__main__":
    sys.exit(main())
