#!/usr/bin/python3
"""Where grains leave a dune of lesdem-barchan, from its VTK snapshots.

Between consecutive snapshots (grains_N.vtp, bed_N.vti, the outline of dune_all.csv, or of
dune.csv for a run without it) it counts
the grains inside the footprint (bed height h > --threshold under the grain) at the first
and outside it at the second, by where they are at the second, relative to the dune then:
  behind  upstream of the crest, |z - z_c| < 0.7 W/2: the dune's base, left where it lay
  flanks  upstream of the crest, further out
  centre  downstream of the crest, |z - z_c| < 0.5 W/2: over the slip face
  horns   downstream, 0.5-1 W/2
  beside  downstream, beyond W/2
with the median distance each group moved between the snapshots, and the grains that join
the footprint. It also gives the rate at which a dune that leaves its whole base behind
would lose grains: (floor grains under the footprint / footprint area) x W x C.

Usage: barchan_leak.py [--threshold 7.5e-4] [--csv OUT.csv] [--png OUT.png] RUN_DIR
Needs numpy (Debian: /usr/bin/python3, python3-numpy); the PNG also matplotlib."""
import argparse
import csv
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_lib as pl  # noqa: E402

np = pl.np
GROUPS = ["behind", "flanks", "centre", "horns", "beside"]
FLOOR = 3e-4  # a floor grain: centre below this, m (d = 0.5 mm)


def snapshot_times(run):
    """{N: t} of the grains_N.vtp files listed in grains.pvd."""
    text = open(os.path.join(run, "grains.pvd")).read()
    return {int(re.search(r"grains_(\d+)\.vtp", f).group(1)): float(t)
            for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)}


def grains(run, n):
    _, a = pl.read_vtk_appended(os.path.join(run, f"grains_{n}.vtp"))
    return a["id"].astype(np.int64), a["Points"]


def height_under(points, bed):
    """h of the bed map cell under each point."""
    x, z, h = bed
    i = np.clip(np.rint((points[:, 0] - x[0]) / (x[1] - x[0])).astype(int), 0, len(x) - 1)
    k = np.clip(np.rint((points[:, 2] - z[0]) / (z[1] - z[0])).astype(int), 0, len(z) - 1)
    return h[k, i]


def leak(run, threshold):
    times = snapshot_times(run)
    # The outline of every frame (dune_all.csv: also after the dune dissolved; older runs
    # have only dune.csv, the frames while it is a dune).
    table = "dune_all.csv" if os.path.exists(os.path.join(run, "dune_all.csv")) else "dune.csv"
    dune = [r for r in csv.DictReader(open(os.path.join(run, table))) if r["found"] == "1"]
    ns = sorted(n for n in times if os.path.exists(os.path.join(run, f"bed_{n}.vti")))
    rows = []
    for a, b in zip(ns, ns[1:]):
        ida, xa = grains(run, a)
        idb, xb = grains(run, b)
        bed_a = pl.read_height_map(os.path.join(run, f"bed_{a}.vti"))
        ina = height_under(xa, bed_a) > threshold
        inb = height_under(xb, pl.read_height_map(os.path.join(run, f"bed_{b}.vti"))) > threshold
        _, ia, ib = np.intersect1d(ida, idb, return_indices=True)
        left = ina[ia] & ~inb[ib]
        o = min(dune, key=lambda r: abs(float(r["t"]) - times[b]))  # the outline nearest in time
        zc, half_w, x_crest = float(o["zc"]), 0.5 * float(o["W"]), float(o["x_crest"])
        p0, p1 = xa[ia][left], xb[ib][left]
        moved = np.linalg.norm(p1 - p0, axis=1)
        zeta = np.abs(p1[:, 2] - zc) / half_w
        up = p1[:, 0] <= x_crest
        masks = {"behind": up & (zeta < 0.7), "flanks": up & (zeta >= 0.7), "centre": ~up & (zeta < 0.5),
                 "horns": ~up & (zeta >= 0.5) & (zeta <= 1), "beside": ~up & (zeta > 1)}
        dt = times[b] - times[a]
        # The base a dune would leave per second if it moved off it: floor grains under the
        # footprint per unit area, times the width it sweeps, times its celerity.
        area = float(o["area"])
        floor_a = int((ina & (xa[:, 1] < FLOOR)).sum())
        oa = min(dune, key=lambda r: abs(float(r["t"]) - times[a]))
        celerity = (float(o["xc"]) - float(oa["xc"])) / dt
        row = {"t0": times[a], "t1": times[b], "in_dune_t0": int(ina.sum()), "in_dune_t1": int(inb.sum()),
               "left_per_s": left.sum() / dt, "joined_per_s": (~ina[ia] & inb[ib]).sum() / dt,
               "out_of_channel": int(len(np.setdiff1d(ida[ina], idb)))}
        for g in GROUPS:
            m = masks[g]
            row[f"{g}_per_s"] = m.sum() / dt
            row[f"{g}_median_moved_mm"] = float(np.median(moved[m])) * 1e3 if m.any() else float("nan")
        row["celerity_mm_s"] = celerity * 1e3
        row["base_sweep_per_s"] = floor_a / area * 2 * half_w * max(celerity, 0.0) if area > 0 else float("nan")
        row["net_loss_per_s"] = (int(ina.sum()) - int(inb.sum())) / dt
        rows.append(row)
    return rows


def plot(rows, out_png, title):
    if not pl.have_matplotlib("the leak figure"):
        return False
    import matplotlib.pyplot as plt  # the Agg backend: set by have_matplotlib
    t = np.array([0.5 * (r["t0"] + r["t1"]) for r in rows])
    width = 0.8 * np.min(np.diff([r["t0"] for r in rows] + [rows[-1]["t1"]]))
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    bottom = np.zeros(len(rows))
    colours = {"behind": "#8c510a", "flanks": "#d8b365", "centre": "#5ab4ac", "horns": "#01665e", "beside": "#999999"}
    for g in GROUPS:
        v = np.array([r[f"{g}_per_s"] for r in rows])
        ax.bar(t, v, width, bottom=bottom, color=colours[g], label=f"left: {g}")
        bottom += v
    ax.plot(t, [-r["joined_per_s"] for r in rows], "k_", markersize=14, mew=2, label="joined (negative)")
    ax.plot(t, [r["base_sweep_per_s"] for r in rows], "r^--", label="base swept: n_floor W C")
    ax.plot(t, [r["net_loss_per_s"] for r in rows], "ko-", label="net loss")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("grains per second")
    ax.set_title(title)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    tmp = out_png + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, out_png)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threshold", type=float, default=7.5e-4, help="footprint: h above this, m (1.5 d)")
    ap.add_argument("--csv", help="also write the table as CSV here")
    ap.add_argument("--png", help="also draw the groups against time here")
    ap.add_argument("--title", default=None, help="the figure's title (default: the run directory)")
    ap.add_argument("run")
    a = ap.parse_args()
    if np is None:
        sys.exit("barchan_leak.py: numpy missing (apt-get install -y python3-numpy; run with /usr/bin/python3)")
    rows = leak(a.run, a.threshold)
    if not rows:
        sys.exit(f"barchan_leak.py: fewer than two snapshots with bed maps in {a.run}")
    keys = list(rows[0].keys())
    print(" | ".join(keys))
    for r in rows:
        print(" | ".join(f"{r[k]:.3g}" if isinstance(r[k], float) else str(r[k]) for k in keys))
    if a.csv:
        tmp = a.csv + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            w.writerows(rows)
        os.replace(tmp, a.csv)
    if a.png:
        plot(rows, a.png, a.title or a.run)


if __name__ == "__main__":
    main()
