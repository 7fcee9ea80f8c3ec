#!/usr/bin/env python3
"""Figures of the sediment validation runs (docs/validation/sediment.md), from the run folders
of tools/sediment/validation_runs.sh:

    /usr/bin/python3 tools/sediment/plot_sediment.py OUT [--docs docs/validation]

OUT/bingham_* : the Bingham plug profile against the analytic one (bingham.png) and the
plug's speed and fitted half-width (printed);
OUT/bed       : the pressure in the submerged bed against the two hydrostatic laws (bed.png);
OUT/collapse_a*: the deposits of the column collapse and the runout against the aspect ratio
(collapse.png), with the fitted exponent (printed);
OUT/slope*    : the final face angles (printed);
OUT/flushing  : the sequence of frames by phase and regime (flushing.png), the flushed
volume (flushing_volume.png) and the angle of the scour cone's upstream face (printed).
"""
import argparse
import base64
import glob
import os
import re
import struct

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

G = 9.81
TYPES = {"Float64": "<f8", "Float32": "<f4", "UInt8": "<u1", "UInt32": "<u4", "UInt64": "<u8",
         "Int32": "<i4", "Int64": "<i8"}


def read_vtp(path):
    """The arrays of a flumen frame (binary VTK PolyData: a UInt32 byte count, then data)."""
    text = open(path).read()
    arrays = {}
    pattern = (r'<DataArray type="(\w+)" Name="([^"]+)" NumberOfComponents="(\d+)" '
               r'format="binary">\s*(\S+)\s*</DataArray>')
    for kind, name, components, data in re.findall(pattern, text):
        raw = base64.b64decode(data)
        n = struct.unpack("<I", raw[:4])[0]
        a = np.frombuffer(raw[4:4 + n], dtype=TYPES[kind])
        arrays[name] = a.reshape(-1, int(components)) if int(components) > 1 else a
    return arrays


def frames(folder):
    return sorted(glob.glob(os.path.join(folder, "frames", "frame_*.vtp")))


# Bingham plug flow (configs/bingham2d.json): plates 0 and L, body force F, nu, tau_y/rho.
L, F, NU = 1e-3, 2e-4, 1e-6
H, YP = L / 2, L / 4


def bingham_exact(s, yp=YP):
    return np.where(s <= yp, F * (H - yp) ** 2 / (2 * NU),
                    (F * (H ** 2 - s ** 2) / 2 - F * yp * (H - s)) / NU)


def bingham_rows(path, dp):
    f = read_vtp(path)
    fluid = f["kind"] == 0
    y, u = f["position"][fluid, 1], f["velocity"][fluid, 0]
    k = np.round(y / dp - 0.5).astype(int)
    rows = sorted(set(k))
    ys = np.array([(r + 0.5) * dp for r in rows])
    us = np.array([u[k == r].mean() for r in rows])
    return ys, us


def bingham_figures(out, docs):
    fig, ax = plt.subplots(figsize=(6, 4))
    s = np.linspace(0, H, 200)
    ax.plot(np.r_[H - s[::-1], H + s], np.r_[bingham_exact(s[::-1]), bingham_exact(s)] * 1e6,
            "k-", label="analytic")
    for folder in sorted(glob.glob(os.path.join(out, "bingham_*"))):
        name = os.path.basename(folder)
        dp = float(open(os.path.join(folder, "spacing")).read())
        ys, us = bingham_rows(frames(folder)[-1], dp)
        sr = np.abs(ys - H)
        plug = us[sr < YP / 2].mean()
        trials = np.linspace(0.5 * YP, 1.5 * YP, 4001)
        width = trials[np.argmin([np.sum((us - bingham_exact(sr, t)) ** 2) for t in trials])]
        print(f"{name}: plug speed {plug / bingham_exact(0.0) - 1:+.2%}, "
              f"fitted half-width {width / YP - 1:+.2%}")
        ax.plot(ys, us * 1e6, "o", ms=3, label=name.replace("bingham_", ""))
    ax.axvspan(H - YP, H + YP, color="0.9", label="plug |y - L/2| <= L/4")
    ax.set_xlabel("y (m)")
    ax.set_ylabel("u (um/s)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(docs, "sediment_bingham.png"), dpi=110)


def bed_figure(out, docs):
    folder = os.path.join(out, "bed")
    f = read_vtp(frames(folder)[-1])
    fluid = f["kind"] == 0
    z, p = f["position"][fluid, 1], f["pressure"][fluid]
    sediment = f["sediment.regime"][fluid] > 0
    top, surface = 0.1, 0.3
    zz = np.linspace(0, surface, 100)
    fig, ax = plt.subplots(figsize=(4.5, 4.5))
    ax.plot(p[~sediment], z[~sediment], ".", ms=2, color="#6fa8dc", label="water particles")
    ax.plot(p[sediment], z[sediment], ".", ms=3, color="#7f6000", label="sediment particles")
    mixture = np.where(zz > top, 1000 * G * (surface - zz),
                       1000 * G * (surface - top) + 1750 * G * (top - zz))
    ax.plot(mixture, zz, "k-", label="hydrostatic, mixture below the bed")
    ax.plot(1000 * G * (surface - zz), zz, "k:", label="hydrostatic, water only")
    ax.set_xlabel("p (Pa)")
    ax.set_ylabel("z (m)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(docs, "sediment_bed.png"), dpi=110)


def face_angle(f, dp):
    """Angle of the fixed bed's upstream face of the scour cone: a line fitted to the top of
    the fixed sediment of each column, between 20 and 80 % of the height from the bed at
    the dam (x in [2.9, 3.2]) to the undisturbed bed (x < 1)."""
    fixed = (f["kind"] == 0) & (f["sediment.regime"] == 2)
    x = f["position"][fixed]
    cols = {}
    for px, pz in x[:, :2]:
        c = int(np.floor(px / dp))
        cols[c] = max(cols.get(c, -1e9), pz)
    cx = np.array([(c + 0.5) * dp for c in sorted(cols)])
    cz = np.array([cols[c] for c in sorted(cols)]) + dp / 2
    top = np.median(cz[cx < 1.0])
    foot = np.median(cz[(cx > 2.9) & (cx < 3.2)])
    m = (cx > 1.0) & (cx < 2.9) & (cz > foot + 0.2 * (top - foot)) & (cz < foot + 0.8 * (top - foot))
    if m.sum() < 3:
        return float("nan")
    return float(np.degrees(np.arctan(-np.polyfit(cx[m], cz[m], 1)[0])))


def flushing_figures(out, docs):
    folder = os.path.join(out, "flushing")
    files = frames(folder)
    dp = 0.051
    picks = [files[i] for i in (0, len(files) // 5, len(files) // 2, len(files) - 1)]
    fig, axs = plt.subplots(len(picks), 1, figsize=(8, 2.6 * len(picks)))
    for ax, path in zip(axs, picks):
        f = read_vtp(path)
        x, kind, regime = f["position"], f["kind"], f["sediment.regime"]
        for sel, colour, label in ((kind == 1, "0.6", "wall"),
                                   ((kind == 0) & (regime == 0), "#6fa8dc", "water"),
                                   ((kind == 0) & (regime == 1), "#e69138", "mobile sediment"),
                                   ((kind == 0) & (regime == 2), "#5b3a00", "fixed sediment")):
            ax.scatter(x[sel, 0], x[sel, 1], s=2, c=colour, label=label, linewidths=0)
        ax.set_aspect("equal")
        ax.set_xlim(-0.3, 4.6)
        ax.set_ylim(-0.3, 3.3)
        t = f["TimeValue"][0]
        ax.set_title(f"t = {t:.1f} s, upstream face {face_angle(f, dp):.1f} deg", fontsize=9)
    axs[0].legend(loc="upper right", markerscale=4, fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(docs, "sediment_flushing.png"), dpi=90)
    for path in files[::4] + [files[-1]]:
        f = read_vtp(path)
        print(f"flushing t = {f['TimeValue'][0]:.1f} s: face angle {face_angle(f, dp):.1f} deg")
    probe = np.genfromtxt(os.path.join(folder, "probes", "sediment.csv"), delimiter=",", names=True)
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ax.plot(probe["t"], probe["flushed_volume"], "k-")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("flushed sediment volume (m^3 per m)")
    fig.tight_layout()
    fig.savefig(os.path.join(docs, "sediment_flushed_volume.png"), dpi=110)
    print(f"flushed volume at t = {probe['t'][-1]:.1f} s: {probe['flushed_volume'][-1]:.3f} m^3/m")


def summary_figure(folder, name):
    import json
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)["component_figures"]["sediment.mohr_coulomb"][name]


def collapse_figure(out, docs, phi=30.0, dp=0.01, height=0.2):
    """Column collapse (configs/column_collapse2d.json, H0 = 0.2 m, L0 = H0/a)."""
    cases = [(a, os.path.join(out, f"collapse_a{a}")) for a in ("0.5", "1", "2")]
    cases = [(float(a), d) for a, d in cases if os.path.isdir(d)]
    if not cases:
        return
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.4))
    a_values, runouts = [], []
    for a, folder in cases:
        length = height / a
        f = read_vtp(frames(folder)[-1])
        x = f["position"][f["kind"] == 0]
        columns = np.floor(x[:, 0] / dp).astype(int)
        tops = {c: x[columns == c, 1].max() + dp / 2 for c in np.unique(columns)}
        cx = np.array(sorted(tops)) * dp + dp / 2
        left.step(cx, [tops[c] for c in sorted(tops)], where="mid", label=f"a = {a:g}")
        left.plot([0, length, length], [height, height, 0], "k:", lw=0.8)
        front = summary_figure(folder, "front")
        a_values.append(a)
        runouts.append((front - length) / length)
        print(f"collapse a = {a:g}: (L_inf - L0)/L0 = {runouts[-1]:.3f}, front {front:.3f} m")
    n, c = np.polyfit(np.log(a_values), np.log(runouts), 1)
    print(f"collapse: fitted (L_inf - L0)/L0 = {np.exp(c):.2f} a^{n:.2f}")
    left.set_xlabel("x (m)")
    left.set_ylabel("deposit surface (m)")
    left.legend(fontsize=8)
    a = np.linspace(0.4, 2.5, 50)
    t = np.tan(np.radians(phi))
    heap = np.where(a <= 2 * t, a / (2 * t), np.sqrt(2 * a / t) - 1)
    right.loglog(a_values, runouts, "ko", label=f"flumen: {np.exp(c):.2f} a^{n:.2f}")
    right.loglog(a, 1.2 * a, "b--", label="Lube et al. 2005: 1.2 a")
    right.loglog(a, heap, "g:", label="heap at rest at phi")
    right.set_xlabel("a = H0/L0")
    right.set_ylabel("(L_inf - L0)/L0")
    right.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(docs, "sediment_collapse.png"), dpi=110)


def slope_figures(out):
    for name in ("slope40", "slope25", "slope40_submerged", "slope25_submerged",
                 "slope40_submerged_H10", "slope25_submerged_H10"):
        folder = os.path.join(out, name)
        if os.path.isdir(folder):
            print(f"{name}: final face angle {summary_figure(folder, 'face_angle_deg'):.1f} deg")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("out")
    parser.add_argument("--docs", default="docs/validation")
    a = parser.parse_args()
    bingham_figures(a.out, a.docs)
    bed_figure(a.out, a.docs)
    slope_figures(a.out)
    collapse_figure(a.out, a.docs)
    flushing_figures(a.out, a.docs)


if __name__ == "__main__":
    main()
