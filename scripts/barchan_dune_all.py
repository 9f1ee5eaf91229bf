#!/usr/bin/python3
"""A lesdem-barchan dune's whole record: L, W, L_h (in L_drag) and its footprint volume (as a
fraction of the first frame's) against t / t_c, from dune_all.csv and summary.json, with the
time the analysis calls the dune dissolved (volume below half) marked. dune.csv, which the
run's own L_W_Lh.png draws, stops there; dune_all.csv follows what is left to the run's end.

Usage: barchan_dune_all.py [--png OUT.png] [--title T] RUN_DIR
Prints one row per second of flow. Needs matplotlib for the PNG (Debian: /usr/bin/python3)."""
import argparse
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_lib as pl  # noqa: E402


def record(run):
    rows = [r for r in csv.DictReader(open(os.path.join(run, "dune_all.csv"))) if r["found"] == "1"]
    s = json.load(open(os.path.join(run, "summary.json")))
    # L_drag as the run took it: dune.csv's first length over dune_normalised.csv's.
    first = next(csv.DictReader(open(os.path.join(run, "dune.csv"))))
    first_norm = next(csv.DictReader(open(os.path.join(run, "dune_normalised.csv"))))
    l_drag = float(first["L"]) / float(first_norm["L_over_Ldrag"])
    tc = s["t_c"] if s.get("t_c") else float("nan")
    v0 = float(rows[0]["volume"])
    out = [{"t": float(r["t"]), "t_over_tc": float(r["t"]) / tc, "L": float(r["L"]) / l_drag, "W": float(r["W"]) / l_drag,
            "Lh": float(r["Lh"]) / l_drag, "volume": float(r["volume"]) / v0, "horns": r["horns"] == "1"} for r in rows]
    return out, tc, s.get("dune_dissolved_at")


def plot(rows, tc, dissolved, out_png, title):
    if not pl.have_matplotlib("the dune-record figure"):
        return
    import matplotlib.pyplot as plt  # the Agg backend: set by have_matplotlib
    x = [r["t_over_tc"] for r in rows]
    fig, (a, b) = plt.subplots(2, 1, figsize=(7.5, 6.0), sharex=True)
    for key, label in (("L", "L"), ("W", "W"), ("Lh", "L_h")):
        a.plot(x, [r[key] for r in rows], label=label)
    a.set_ylabel("length / L_drag")
    b.plot(x, [r["volume"] for r in rows], "k")
    b.axhline(0.5, color="grey", lw=0.6, ls=":")
    b.set_ylabel("footprint volume / first frame's")
    b.set_xlabel(f"t / t_c (t_c = {tc:.2f} s)")
    for ax in (a, b):
        ax.axvline(2.5, color="grey", lw=0.8, ls="--")
        if dissolved is not None and math.isfinite(dissolved):
            ax.axvline(dissolved / tc, color="r", lw=0.8, ls="--")
    a.legend(fontsize=8, title="red: volume < 1/2 (dissolved); grey: 2.5 t_c", title_fontsize=7)
    a.set_title(title)
    fig.tight_layout()
    tmp = out_png + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, out_png)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--png", help="draw the record here")
    ap.add_argument("--title", default=None, help="the figure's title (default: the run directory)")
    ap.add_argument("run")
    a = ap.parse_args()
    rows, tc, dissolved = record(a.run)
    print("t (s) | t/t_c | L | W | L_h (L_drag) | volume | horns")
    last = -1.0
    for r in rows:
        if r["t"] - last >= 0.999 or r is rows[-1]:
            print(f"{r['t']:.2f} | {r['t_over_tc']:.2f} | {r['L']:.1f} | {r['W']:.1f} | {r['Lh']:.1f} | {r['volume']:.2f} | "
                  f"{'yes' if r['horns'] else 'no'}")
            last = r["t"]
    if a.png:
        plot(rows, tc, dissolved, a.png, a.title or a.run)


if __name__ == "__main__":
    main()
