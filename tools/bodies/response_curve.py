#!/usr/bin/env python3
"""The heave response curve of the floating box in the wave flume (issue 15; slide 49 of
the seed): configs/floating_box_waves2d.json run at several wave periods, from long waves
(wavelength >= 10 B, where the box must follow the surface) to short ones. For each run
the first harmonic of the box's heave z(t) is fitted over 4 wave periods after the whole
wave train has reached the box, t0 = T_r + x_box/c_g + 2 T (as the wave gauges of
docs/physics/waves.md 6.10), and divided by the asked wave amplitude H/2 (the flume makes
Biesel's H within a few per cent: docs/validation/waves.md). Writes
docs/validation/bodies_response.csv and docs/validation/bodies_response.png.

    /usr/bin/python3 tools/bodies/response_curve.py [--spacing 0.025] [--out /tmp/response]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEPTH, G, X_BOX, BEAM = 0.5, 9.81, 3.0, 0.4


def wave_number(omega):
    k = omega * omega / G
    for _ in range(100):
        t = math.tanh(k * DEPTH)
        k -= (G * k * t - omega * omega) / (G * t + G * k * DEPTH * (1 - t * t))
    return k


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--spacing", type=float, default=0.05)
    ap.add_argument("--out", default="/tmp/flumen_response")
    ap.add_argument("--periods", default="2.9510,2.0,1.6254,1.2,1.0216,0.8")
    ap.add_argument("--binary", default=os.path.join(ROOT, "build/bin/flumen"))
    args = ap.parse_args()
    rows = []
    for T in [float(p) for p in args.periods.split(",")]:
        omega = 2 * math.pi / T
        k = wave_number(omega)
        L = 2 * math.pi / k
        cg = omega / (2 * k) * (1 + 2 * k * DEPTH / math.sinh(2 * k * DEPTH))
        H = min(0.06, 0.02 * L)  # steepness H/L <= 0.02
        ramp = 2 * T
        t0 = ramp + X_BOX / cg + 2 * T
        t1 = t0 + 4 * T
        out = os.path.join(args.out, f"T{T:.4f}_dp{args.spacing}")
        cmd = [args.binary, "run", os.path.join(ROOT, "configs/floating_box_waves2d.json"),
               "--out", out, "--overwrite", "--log-level", "warn",
               "--set", f"components.3.period={T}", "--set", f"components.3.wave_height={H}",
               "--set", f"run.end_time={t1 + 0.2:.3f}", "--set", "output.frame_interval=0",
               "--set", f"discretisation.spacing={args.spacing}"]
        wall = time.time()
        subprocess.run(cmd, check=True)
        wall = time.time() - wall
        d = np.genfromtxt(os.path.join(out, "probes/body_box.csv"), delimiter=",", names=True)
        w = (d["t"] >= t0) & (d["t"] <= t1)
        t, z = d["t"][w], d["y"][w]
        A = np.column_stack([np.ones_like(t), t - t.mean(), np.cos(omega * t), np.sin(omega * t)])
        c = np.linalg.lstsq(A, z, rcond=None)[0]
        heave = math.hypot(c[2], c[3])
        summary = json.load(open(os.path.join(out, "summary.json")))
        rows.append({"period_s": T, "wavelength_m": L, "wavelength_over_beam": L / BEAM,
                     "wave_height_m": H, "heave_amplitude_m": heave,
                     "heave_over_wave_amplitude": heave / (H / 2),
                     "steps": summary.get("steps"), "wall_s": round(wall, 1)})
        print(json.dumps(rows[-1]), flush=True)
    name = os.path.join(ROOT, "docs/validation/bodies_response")
    with open(name + ".csv", "w", newline="") as f:
        f.write(f"# tools/bodies/response_curve.py --spacing {args.spacing}: heave of the "
                "floating box (B = 0.4 m, draft 0.1 m) in configs/floating_box_waves2d.json, "
                "first harmonic over 4 periods, against the asked wave amplitude H/2\n")
        wtr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        wtr.writeheader()
        wtr.writerows(rows)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot", file=sys.stderr)
        return
    x = [r["wavelength_over_beam"] for r in rows]
    y = [r["heave_over_wave_amplitude"] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(x, y, "o-", label=f"flumen, dp = {args.spacing} m")
    ax.axhline(1.0, color="k", lw=0.8, ls="--", label="follows the surface")
    ax.axvspan(10, max(x) * 1.1, color="0.9", label="long waves, lambda >= 10 B")
    ax.set_xscale("log")
    ax.set_xlabel("wavelength / beam")
    ax.set_ylabel("heave amplitude / wave amplitude")
    ax.set_title("Floating box in heave (B = 0.4 m, D = 0.1 m, d = 0.5 m)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(name + ".png", dpi=120)


if __name__ == "__main__":
    main()
