#!/usr/bin/env python3
"""Plots of the rigid-body validation runs (docs/validation/bodies.md): the floating box's
draft against Archimedes, the free heave decay against the natural period T_n, the roll
of a stable and an unstable box, and the sinking box at rest on the bed. Each argument is
a run folder (its probes/body_*.csv), given as name=folder:

    /usr/bin/python3 tools/bodies/plot_bodies.py archimedes=DIR decay=DIR roll_stable=DIR \\
        roll_unstable=DIR sinking=DIR [--out docs/validation/bodies.png]

The folders come from tools/bodies/validation_runs.sh.
"""
import argparse
import glob
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

RHO, G = 1000.0, 9.81


def probe(folder):
    files = glob.glob(os.path.join(folder, "probes", "body_*.csv"))
    return np.genfromtxt(files[0], delimiter=",", names=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", default="docs/validation/bodies.png")
    args = ap.parse_args()
    runs = dict(r.split("=", 1) for r in args.runs)
    fig, ax = plt.subplots(2, 2, figsize=(10, 7))
    if "archimedes" in runs:  # B = 0.4, H = 0.2, density 500: D = 0.1
        d = probe(runs["archimedes"])
        draft = 0.5 - (d["y"] - 0.1)
        a = ax[0, 0]
        a.plot(d["t"], draft * 1000, label="flumen")
        a.axhline(100, color="k", ls="--", lw=0.8, label="Archimedes D = M/(rho0 B)")
        a.axhspan(98, 102, color="0.9", label="+-2 %")
        a.set_xlabel("t (s)"), a.set_ylabel("draft (mm)"), a.set_title("Floating box, density 500")
        a.legend(fontsize=8)
    if "decay" in runs:  # B = 0.4, H = 0.4, D = 0.2, released 0.1 D deeper
        d = probe(runs["decay"])
        B, M = 0.4, 500 * 0.16
        a33 = 0.5 * 1.51 * RHO * math.pi * (B / 2) ** 2
        Tn = 2 * math.pi * math.sqrt((M + a33) / (RHO * G * B))
        z_eq = d["y"][d["t"] >= d["t"][-1] - 1].mean()
        a = ax[0, 1]
        a.plot(d["t"], (d["y"] - z_eq) * 1000, label="flumen")
        t = d["t"]
        a.plot(t, -20 * np.cos(2 * math.pi * t / Tn) * np.exp(-0.0 * t), "k:", lw=0.8,
               label=f"cos(2 pi t/T_n), T_n = {Tn:.2f} s (undamped)")
        a.set_xlim(0, min(4, t[-1]))
        a.set_xlabel("t (s)"), a.set_ylabel("z - z_eq (mm)"), a.set_title("Free heave decay")
        a.legend(fontsize=8)
    a = ax[1, 0]
    for key, label in (("roll_stable", "B = 0.4, H = 0.2: GM = +0.083 m"),
                       ("roll_unstable", "B = 0.2, H = 0.4: GM = -0.083 m")):
        if key in runs:
            d = probe(runs[key])
            a.plot(d["t"], 10 + np.degrees(d["angle"]), label=label)
    a.axhline(0, color="k", lw=0.8)
    a.set_xlabel("t (s)"), a.set_ylabel("tilt (deg)"), a.set_title("Roll, released at 10 degrees")
    a.legend(fontsize=8)
    if "sinking" in runs:  # 0.2 x 0.1, density 2000
        d = probe(runs["sinking"])
        a = ax[1, 1]
        a.plot(d["t"], (d["y"] - 0.05) * 1000, label="bottom face of the box")
        a.axhline(0, color="k", lw=0.8, label="bed")
        a.set_xlabel("t (s)"), a.set_ylabel("height above the bed (mm)")
        a.set_title("Sinking box, density 2000")
        a.set_yscale("symlog", linthresh=0.1)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
