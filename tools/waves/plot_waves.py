#!/usr/bin/env python3
"""Plots and the table of docs/validation/waves.md from the runs of
tools/waves/validation_runs.sh: eta(t) at the gauges against linear theory, Biesel's
transfer functions with the measured points, and the decay of H along the flume.
Usage: plot_waves.py RUNS_DIR DOCS_DIR (Debian's python3-numpy and python3-matplotlib)."""
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).parent))
from wave_analysis import (flap_ratio, goda_suzuki, group_velocity, harmonic_fit,  # noqa: E402
                           measured_wave_number, piston_ratio, read_gauge, wave_number, window,
                           zero_up_crossing_heights)

DEPTH = 0.5
# name: (paddle, period T (s), height H (m), reflection pair (m): gauges L/4 apart),
# as validation_runs.sh makes them.
CASES = {
    "piston_kd0.5": ("piston", 2.9510, 0.05, (1.0, 2.571)),
    "piston_kd1.0": ("piston", 1.6254, 0.06, (2.0, 2.785)),
    "piston_kd2.0": ("piston", 1.0216, 0.03, (1.0, 1.393)),
    "flap_kd1.0": ("flap", 1.6254, 0.06, (2.0, 2.785)),
    "piston_kd1.0_fine": ("piston", 1.6254, 0.06, (2.0, 2.785)),
}


def gauges(run):
    out = {}
    for f in sorted((run / "probes").glob("gauge_*.csv")):
        out[float(f.stem.split("_", 1)[1].rstrip("m"))] = read_gauge(f)
    return dict(sorted(out.items()))


def analyse(run, paddle, T, H, pair):
    w = 2 * math.pi / T
    k = wave_number(w, DEPTH)
    cg = group_velocity(w, k, DEPTH)
    ratio = piston_ratio(k * DEPTH) if paddle == "piston" else flap_ratio(k * DEPTH)
    rows = []
    for x, (t, e) in gauges(run).items():
        t0 = 2 * T + x / cg + 2 * T
        tw, ew = window(t, e, t0, t0 + 5 * T)
        if len(tw) < 100 or tw[-1] < t0 + 4.9 * T:
            continue
        z, mean = harmonic_fit(tw, ew, w)
        hz = zero_up_crossing_heights(tw, ew)
        rows.append({"x": x, "t0": t0, "z1": z[0], "H1": 2 * abs(z[0]),
                     "Hzc": hz.mean() if len(hz) else float("nan"), "mean": mean})
    # Wave number from 2 d and 4 d; reflection over the last 5 periods of the run.
    g = gauges(run)
    z = {rw["x"]: rw["z1"] for rw in rows}
    km = measured_wave_number(z[1.0], z[2.0], 1.0, 2.0, k) if 1.0 in z and 2.0 in z else float("nan")
    fits = []
    for x in pair:
        t, e = g[x]
        tw, ew = window(t, e, t[-1] - 5 * T, t[-1])
        fits.append(harmonic_fit(tw, ew, w)[0][0])
    a_i, a_r = goda_suzuki(fits[0], fits[1], pair[0], pair[1], k)
    return {"k": k, "w": w, "cg": cg, "ratio": ratio, "stroke": H / ratio, "rows": rows,
            "k_measured": km, "R": abs(a_r) / abs(a_i)}


def main():
    runs, docs = Path(sys.argv[1]), Path(sys.argv[2])
    results = {}
    for name, (paddle, T, H, pair) in CASES.items():
        if (runs / name / "summary.json").exists():
            results[name] = analyse(runs / name, *CASES[name])
    table = ["| case | kd | H (m) | H/L | x (m) | x/d | H1/H | H_zc/H | mean level (mm) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name, r in results.items():
        paddle, T, H, pair = CASES[name]
        for row in r["rows"]:
            if row["x"] > 4 * DEPTH + 1e-9:
                continue
            table.append(f"| {name} | {r['k'] * DEPTH:.2f} | {H} | {H * r['k'] / (2 * math.pi):.3f} "
                         f"| {row['x']:.1f} | {row['x'] / DEPTH:.0f} | {row['H1'] / H:.3f} "
                         f"| {row['Hzc'] / H:.3f} | {1000 * row['mean']:+.2f} |")

    # eta(t) at the gauge of 4 d against (H/2) cos(w t - k x + phase of the fit).
    fig, axes = plt.subplots(len(results), 1, figsize=(9, 2.4 * len(results)), squeeze=False)
    for ax, (name, r) in zip(axes[:, 0], results.items()):
        paddle, T, H, pair = CASES[name]
        for x, (t, e) in gauges(runs / name).items():
            if abs(x - 4 * DEPTH) > 1e-9:
                continue
            ax.plot(t, 1000 * e, lw=0.8, label=f"flumen, x = {x} m (4 d)")
            row = next((rw for rw in r["rows"] if rw["x"] == x), None)
            if row is None:  # the run ends before the window at this gauge
                continue
            tt = np.linspace(row["t0"], row["t0"] + 5 * T, 400)
            # Linear theory: height H (Biesel), phase of the measured first harmonic.
            ax.plot(tt, 1000 * H / 2 * np.cos(r["w"] * tt + np.angle(row["z1"])), "k--", lw=1,
                    label="linear theory, H = Biesel")
        ax.set_title(f"{name}: kd = {r['k'] * DEPTH:.2f}, T = {T} s, H = {H} m", fontsize=9)
        ax.set_ylabel("eta (mm)")
        ax.legend(fontsize=7, loc="lower left")
    axes[-1, 0].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(docs / "waves_eta.png", dpi=110)

    # Transfer functions with the measured points (first harmonic at 4 d over the stroke).
    fig, ax = plt.subplots(figsize=(6, 4))
    kd = np.linspace(0.05, 3.5, 300)
    ax.plot(kd, [piston_ratio(v) for v in kd], "k-", label="piston (Biesel)")
    ax.plot(kd, [flap_ratio(v) for v in kd], "k--", label="flap hinged at the bed (Biesel)")
    for name, r in results.items():
        for row in r["rows"]:
            if abs(row["x"] - 4 * DEPTH) < 1e-9:
                ax.plot(r["k"] * DEPTH, row["H1"] / r["stroke"], "o" if "piston" in name else "s",
                        label=f"flumen {name}, 4 d")
    ax.set_xlabel("kd")
    ax.set_ylabel("H / S0")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(docs / "waves_transfer.png", dpi=110)

    # Decay of the first-harmonic height along the flume (kd = 1.0, long flume).
    decay = ""
    if "piston_kd1.0" in results:
        r = results["piston_kd1.0"]
        L = 2 * math.pi / r["k"]
        xs = np.array([rw["x"] for rw in r["rows"]])
        hs = np.array([rw["H1"] for rw in r["rows"]]) / CASES["piston_kd1.0"][2]
        far = xs >= 4 * DEPTH
        slope = np.polyfit(xs[far] / L, np.log(hs[far]), 1)[0]
        decay = (f"Decay along the flume at kd = 1: {100 * (1 - math.exp(slope)):.1f} % per wavelength (fit of log H1 over "
                 f"x = {xs[far].min():g}-{xs[far].max():g} m)")
        fig, ax = plt.subplots(figsize=(6, 3.5))
        ax.plot(xs / L, hs, "o-", label="flumen, first harmonic")
        ax.axhline(1, color="k", lw=0.8)
        ax.set_xlabel("x / L")
        ax.set_ylabel("H1 / H (Biesel)")
        ax.set_title(f"piston kd = 1.0, d/dp = 20: {decay}", fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(docs / "waves_decay.png", dpi=110)
        # Phase speed between 2 d... and the far gauges, and reflection at 2 m / 2 m + L/4 is
        # not in this run (no gauge pair a quarter wavelength apart).
        gz = {rw["x"]: rw["z1"] for rw in r["rows"]}
        if 2.0 in gz and 8.0 in gz:
            km = measured_wave_number(gz[2.0], gz[8.0], 2.0, 8.0, r["k"])
            decay += f"; wave number from x = 2 and 8 m {km:.4f} 1/m against {r['k']:.4f} ({100 * (km / r['k'] - 1):+.2f} %)"
    per_kd = ["| case | kd | k from 2 d and 4 d / k theory | reflection coefficient (last 5 periods) |",
              "|---|---|---|---|"]
    for name, r in results.items():
        per_kd.append(f"| {name} | {r['k'] * DEPTH:.2f} | {r['k_measured'] / r['k']:.4f} | {r['R']:.3f} |")
    (runs / "waves_table.md").write_text("\n".join(table) + "\n\n" + "\n".join(per_kd) + "\n\n" + decay + "\n")
    print("\n".join(per_kd))
    print("\n".join(table))
    print(decay)


if __name__ == "__main__":
    main()
