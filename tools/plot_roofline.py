#!/usr/bin/env python3
"""Roofline of the pair loops (docs/performance.md, "Roofline").

Usage: plot_roofline.py LOOPS.csv OUT.png --bandwidth GB/s --scalar GFLOP/s --vector GFLOP/s

LOOPS.csv has the columns loop, flop_per_pair, streamed_bytes_per_pair, ns_per_pair: the
flops and the bytes read or written from the list and particle arrays per pair (counted
from the code), and the measured time per pair. A loop's attainable rate is
min(peak, intensity x bandwidth) (Williams, Waterman & Patterson 2009, Commun. ACM 52(4)).
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("loops")
    ap.add_argument("out")
    ap.add_argument("--bandwidth", type=float, required=True, help="triad GB/s")
    ap.add_argument("--scalar", type=float, required=True, help="scalar GFLOP/s")
    ap.add_argument("--vector", type=float, required=True, help="SSE2 GFLOP/s")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.loops)))
    xs = [0.05 * 1.1**k for k in range(80)]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(xs, [min(a.vector, x * a.bandwidth) for x in xs], "k-", label="SSE2 peak / triad")
    ax.plot(xs, [min(a.scalar, x * a.bandwidth) for x in xs], "k--", label="scalar peak")
    for r in rows:
        intensity = float(r["flop_per_pair"]) / float(r["streamed_bytes_per_pair"])
        gflops = float(r["flop_per_pair"]) / float(r["ns_per_pair"])
        ax.plot([intensity], [gflops], "o")
        ax.annotate(r["loop"], (intensity, gflops), textcoords="offset points", xytext=(6, -4),
                    fontsize=8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("arithmetic intensity (flop per streamed byte)")
    ax.set_ylabel("GFLOP/s, one thread")
    ax.set_title("flumen pair loops on this machine (1 thread)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
