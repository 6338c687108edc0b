#!/usr/bin/env python3
"""Hydraulic gradient against discharge velocity through a fixed bed, for every drag law.

In a fixed bed (solids at rest) the fluid momentum balance is
    -dp/dy - rho_f g = beta U / eps_f^2          (tfm-numerics.md section 8; MFiX form)
with U the superficial (discharge) velocity and beta evaluated at the interstitial slip U/eps_f.
The hydraulic gradient is the excess-pressure gradient over rho_f g, so
    i = beta U / (eps_f^2 rho_f g),    and the Darcy conductivity is K = U/i as U -> 0.

Sand of seed 003 (coarse sand 0.57-1.8 mm, porosity 0.38, water mu = 1.004e-3 Pa s), with the
D50 of 1 mm as the one diameter a drag law takes. The paper reports K of about 0.0068 m/s.

Checks (verdicts.py): the laws built on Ergun's equation ("ergun", and "gidaspow", Ergun below
its switch porosity of 0.8) reach the Kozeny-Carman conductivity of Ergun's viscous term,
    K = rho_f g d^2 eps_f^3 / (150 mu (1 - eps_f)^2)     (Ergun 1952; tfm-numerics.md section 8),
within 0.1% (at U = 1e-5 m/s the inertial term adds 0.02%); the other laws' K, and every law's
against the paper's 0.0068 m/s (a graded sand, not one diameter), are reported.

Usage: python3 validation/permeability/run.py [path/to/quicksand]
Writes validation/permeability/out/gradient.csv, summary.csv and summary.md (and gradient.png
when matplotlib is present), and exits 1 when a check fails.
"""
import csv
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from verdicts import Check, plotting, write_summary  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
QUICKSAND = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "..", "build", "quicksand")

RHO_F, MU_F, G = 1000.0, 1.004e-3, 9.81
EPS_F, D = 0.38, 1.0e-3
K_PAPER = 0.0068  # m/s, seed 003 section 5
LAWS = ["syamlal-obrien", "ergun", "gidaspow", "gidaspow-blend", "di-felice", "wen-yu"]


def beta(law, slip):
    out = subprocess.run([QUICKSAND, "closure", "drag", law, f"eps_f={EPS_F}", f"slip={slip!r}", f"d={D}",
                          f"rho_f={RHO_F}", f"mu_f={MU_F}"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)["beta"]


def gradient(law, discharge):
    return beta(law, discharge / EPS_F) * discharge / (EPS_F ** 2 * RHO_F * G)


def main():
    os.makedirs(os.path.join(HERE, "out"), exist_ok=True)
    discharges = [1e-5 * 10 ** (k / 8.0) for k in range(0, 33)]  # 1e-5 .. 1e-1 m/s
    rows, summary = [], []
    for law in LAWS:
        gradients = [gradient(law, u) for u in discharges]
        k_darcy = discharges[0] / gradients[0]
        # First discharge at which i departs 10% from Darcy's line (either way), and its particle
        # Reynolds number.
        onset = next((u for u, i in zip(discharges, gradients) if abs(i * k_darcy / u - 1.0) > 0.1), float("nan"))
        reynolds = RHO_F * D * onset / MU_F
        summary.append((law, k_darcy, onset, reynolds))
        rows += [(law, u, i) for u, i in zip(discharges, gradients)]
    with open(os.path.join(HERE, "out", "gradient.csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["law", "discharge [m/s]", "hydraulic gradient [-]"])
        writer.writerows(rows)
    k_ergun = RHO_F * G * D ** 2 * EPS_F ** 3 / (150.0 * MU_F * (1.0 - EPS_F) ** 2)
    checks = []
    for law, k, onset, re in summary:
        if law in ("ergun", "gidaspow"):
            checks.append(Check(f"{law}: Darcy conductivity K", k, k_ergun,
                                "Kozeny-Carman from Ergun's viscous term, rho g d^2 eps^3 / (150 mu (1 - eps)^2)", "relative", 0.001, "m/s"))
        else:
            checks.append(Check(f"{law}: Darcy conductivity K", k, k_ergun,
                                "Ergun's K beside a law not built on it, reported", "reported", unit="m/s"))
        checks.append(Check(f"{law}: K against the paper's", k, K_PAPER,
                            "seed 003 section 5, a graded sand (0.57-1.8 mm) against one diameter of 1 mm, reported", "reported", unit="m/s"))
        checks.append(Check(f"{law}: particle Reynolds number where i departs 10% from Darcy", re, 4.0,
                            "seed 000's claim of a departure at R_p about 1-4 (its R_p and fit are its own), reported", "reported"))
    pyplot = plotting()
    if pyplot is not None:
        fig, ax = pyplot.subplots(figsize=(6, 4.5))
        for law in LAWS:
            ax.loglog([r[1] for r in rows if r[0] == law], [r[2] for r in rows if r[0] == law], label=law)
        ax.loglog(discharges, [u / K_PAPER for u in discharges], "k--", label="Darcy, K = 0.0068 m/s (seed 003)")
        ax.loglog(discharges, [u / k_ergun for u in discharges], "k:", label="Darcy, Kozeny-Carman (Ergun)")
        ax.set_xlabel("discharge velocity U [m/s]")
        ax.set_ylabel("hydraulic gradient i [-]")
        ax.set_title("Fixed bed, d = 1 mm, porosity 0.38")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(HERE, "out", "gradient.png"), dpi=120)
    return write_summary(os.path.join(HERE, "out"), "Darcy conductivity of a fixed bed, every drag law (seeds 000, 003)", checks)


if __name__ == "__main__":
    sys.exit(main())
