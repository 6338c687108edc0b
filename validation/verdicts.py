"""Checks with references, tolerances and verdicts, shared by the validation cases.

A case collects Check rows (quicksand's value, the reference, where the reference comes from,
the tolerance and how it is applied) and calls write_summary(), which writes
  summary.csv   one row per check: name, value, reference, source, tolerance, verdict
  summary.md    the same as a table, the case's notes below it
and returns the process exit code: 0 when every check passed, 1 when one failed. A row whose
reference cannot be compared at matched settings is written with the verdict "reported" and the
reason, and does not decide the exit code. read_csv reads quicksand's CSV outputs for the cases,
checkpoint_time where a run's checkpoint stands, substitute a line of an example scene's text;
run_logged runs quicksand and keeps its output and wall time, which seconds and summary_line
read back.
"""
import csv
import math
import os
import re
from dataclasses import dataclass


@dataclass
class Check:
    name: str
    value: float
    reference: float
    source: str
    # "relative": |value - reference| <= tolerance |reference|; "absolute": <= tolerance;
    # "at most" / "at least": value <= reference (+ tolerance) / value >= reference (- tolerance);
    # "reported": no verdict (the source says why).
    kind: str = "relative"
    tolerance: float = 0.0
    unit: str = ""

    def passed(self):
        """True, False, or None for a reported row. A Python bool: a value read with numpy or
        h5py compares to a numpy bool, which `is False` does not match."""
        if self.kind == "reported":
            return None
        value, reference = float(self.value), float(self.reference)
        if not (math.isfinite(value) and math.isfinite(reference)):
            return False
        if self.kind == "relative":
            return bool(abs(value - reference) <= self.tolerance * abs(reference))
        if self.kind == "absolute":
            return bool(abs(value - reference) <= self.tolerance)
        if self.kind == "at most":
            return bool(value <= reference + self.tolerance)
        if self.kind == "at least":
            return bool(value >= reference - self.tolerance)
        raise ValueError(f"unknown check kind {self.kind!r}")

    def verdict(self):
        passed = self.passed()
        return "reported" if passed is None else ("pass" if passed else "FAIL")

    def tolerance_text(self):
        if self.kind == "reported":
            return "-"
        if self.kind == "relative":
            return f"{100 * self.tolerance:g}%"
        if self.kind == "absolute":
            return f"+-{self.tolerance:g} {self.unit}".strip()
        sign = "-" if self.kind == "at least" else "+"
        return f"{self.kind} reference" + (f" {sign} {self.tolerance:g}" if self.tolerance else "")


def number(v):
    """A value for the table; "-" for a reference that is not a number (a reported row's)."""
    if isinstance(v, float):
        return f"{v:.4g}" if math.isfinite(v) else "-"
    return str(v)


def write_summary(directory, title, checks, notes=()):
    """Writes summary.csv and summary.md into directory, prints the table; returns the exit code."""
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "summary.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["check", "value", "reference", "unit", "source", "tolerance", "verdict"])
        for c in checks:
            writer.writerow([c.name, repr(c.value), repr(c.reference), c.unit, c.source, c.tolerance_text(), c.verdict()])
    lines = [f"# {title}", "", "| check | quicksand | reference | tolerance | verdict | source |", "|---|---|---|---|---|---|"]
    for c in checks:
        unit = f" {c.unit}" if c.unit else ""
        reference = number(c.reference) + (unit if math.isfinite(c.reference) else "")
        lines.append(f"| {c.name} | {number(c.value)}{unit} | {reference} | {c.tolerance_text()} | "
                     f"{'**FAIL**' if c.verdict() == 'FAIL' else c.verdict()} | {c.source} |")
    failed = [c for c in checks if c.passed() is False]
    lines += ["", f"{len(checks) - len(failed)} of {len(checks)} checks without a failure; "
              f"{'all passed' if not failed else 'FAILED: ' + ', '.join(c.name for c in failed)}.", ""]
    lines += list(notes)
    text = "\n".join(lines) + "\n"
    with open(os.path.join(directory, "summary.md"), "w") as f:
        f.write(text)
    print(text)
    return 1 if failed else 0


def read_csv(path):
    """A quicksand CSV (a monitor, dem.csv, protocol.csv, a region's) as one dict a row, keyed by
    the column names without their units ("time [s]" -> "time")."""
    with open(path) as f:
        rows = list(csv.reader(f))
    names = [re.sub(r" \[.*\]$", "", h) for h in rows[0]]
    return [dict(zip(names, map(float, r))) for r in rows[1:]]


def checkpoint_time(directory):
    """The time [s] of the checkpoint a run left in directory (checkpoint.h5), or None where it
    left none: where a run stopped will go on from with --restart."""
    path = os.path.join(directory, "checkpoint.h5")
    if not os.path.exists(path):
        return None
    import h5py
    with h5py.File(path, "r") as f:
        return float(f["run/time"][()])


def plotting():
    """matplotlib's pyplot on a file-only backend, or None (with a note) where it is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as pyplot
        return pyplot
    except ImportError:
        print("matplotlib is missing (./setup installs python3-matplotlib): no plots")
        return None


def substitute(text, pattern, replacement, what):
    """text with the one line matching pattern replaced (re.M); a scene not in its example's form,
    with no such line or several, stops the script, naming what was looked for."""
    import sys
    new, count = re.subn(pattern, replacement, text, count=1, flags=re.M)
    if count != 1:
        sys.exit(f"the scene has no line matching {pattern!r} ({what}); give the example's form")
    return new


def run_logged(command, directory, name):
    """Runs command, writes its output to directory/<name>.log and its wall time [s] to
    <name>.seconds; a failed run stops the script with its error."""
    import subprocess
    import sys
    import time
    print("running:", " ".join(command), flush=True)
    started = time.time()
    result = subprocess.run(command, capture_output=True, text=True)
    elapsed = time.time() - started
    with open(os.path.join(directory, f"{name}.log"), "w") as f:
        f.write(result.stdout + result.stderr)
    if result.returncode != 0:
        sys.exit(f"{name} run failed ({result.returncode}):\n{result.stderr}")
    with open(os.path.join(directory, f"{name}.seconds"), "w") as f:
        f.write(f"{elapsed:.1f}\n")


def seconds(directory, name):
    """The wall time run_logged wrote for name, NaN where there is none."""
    path = os.path.join(directory, f"{name}.seconds")
    return float(open(path).read()) if os.path.exists(path) else float("nan")


def summary_line(directory, name):
    """The last "summary:" line of name's log, empty where there is none."""
    path = os.path.join(directory, f"{name}.log")
    lines = [l for l in open(path) if l.startswith("summary:")] if os.path.exists(path) else []
    return lines[-1].strip() if lines else ""
