#!/usr/bin/env python3
"""Collects scripts/barchan-scenes runs (RUNS/<series>/<scene>_<seed>/summary.json) into a table
of the dune's measures per scene: each realisation, and per scene the mean and range of C,
t_c, L, W and L_h over the realisations; the paired differences (same seed, same flow after
the seed) say whether a scene moves the dune beyond the realisations' spread.

    /usr/bin/python3 scripts/barchan_scenes_report.py RUNS OUT_DIR [NAME]

writes OUT_DIR/NAME.{csv,json} (NAME: scenes by default), prints the table and, for the scenes
table with matplotlib, plots C against the measured Shields number per scene beside the paper's
case 1 (OUT_DIR/celerity_vs_shields.png). scripts/barchan-sleep uses NAME = sleep.
"""
import csv
import glob
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_lib  # noqa: E402

KEYS = [("theta_imposed", "theta imposed", 1.0), ("celerity", "C (mm/s)", 1e3), ("t_c", "t_c (s)", 1.0), ("L_eq_over_Ldrag", "L_eq / L_drag", 1.0),
        ("W_eq_over_Ldrag", "W_eq / L_drag", 1.0), ("Lh_eq_over_Ldrag", "L_h,eq / L_drag", 1.0),
        ("t_horns_over_tc", "horns first (t / t_c)", 1.0), ("shields_measured", "theta", 1.0),
        ("grains_final", "grains left", 1.0), ("plane_crossings", "plane crossings", 1.0),
        ("seconds_per_simulated_second", "wall s per simulated s", 1.0), ("asleep_fraction", "asleep", 1.0)]


def num(x):
    return x if isinstance(x, (int, float)) and x == x else float("nan")


def main(runs, out_dir, name="scenes"):
    rows = []
    for f in sorted(glob.glob(os.path.join(runs, "*", "*_*", "summary.json"))):
        s = json.load(open(f))
        series = os.path.basename(os.path.dirname(os.path.dirname(f)))
        scene, seed = os.path.basename(os.path.dirname(f)).rsplit("_", 1)
        r = {"series": series, "scene": scene, "seed": int(seed), "coupling": s.get("coupling", ""),
             "t_after_seed": s["parameters"].get("t_after_seed"), "u_bulk": s["parameters"].get("u_bulk")}
        for k, _, scale in KEYS:
            r[k] = num(s.get(k)) * scale
        # Grains through the flux planes, all planes and intervals (the paper's Fig. 13 counts).
        crossings = s.get("grains_crossing_planes")
        r["plane_crossings"] = float(sum(sum(c) if isinstance(c, list) else c for c in crossings)) if isinstance(crossings, list) else float("nan")
        # The Shields number of the flow imposed on the pile (the spin-up's u*), the paper's theta.
        pr = s["parameters"]
        r["theta_imposed"] = num(s.get("u_tau_spinup")) ** 2 / ((pr.get("rho_p", 2500.0) / 1000.0 - 1.0) * 9.81 * pr.get("d", 5e-4))
        rows.append(r)
    if not rows:
        sys.exit("barchan_scenes_report: no runs under " + runs)
    groups = {}
    for r in rows:
        groups.setdefault((r["series"], r["scene"]), []).append(r)
    summary = []
    for (series, scene), rs in sorted(groups.items()):
        g = {"series": series, "scene": scene, "realisations": len(rs)}
        for k, _, _ in KEYS:
            v = [r[k] for r in rs if r[k] == r[k]]
            g[k + "_mean"] = statistics.mean(v) if v else float("nan")
            g[k + "_min"] = min(v) if v else float("nan")
            g[k + "_max"] = max(v) if v else float("nan")
        summary.append(g)
    # Paired differences against the paper scene of the same series and seed.
    for r in rows:
        ref = [q for q in rows if q["series"] == r["series"] and q["scene"] == "paper" and q["seed"] == r["seed"]]
        r["celerity_over_paired_paper"] = r["celerity"] / ref[0]["celerity"] if ref and ref[0]["celerity"] > 0 else float("nan")
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, name + ".csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out_dir, name + ".json"), "w") as fh:
        json.dump({"runs": rows, "scenes": summary}, fh, indent=1)
    print("| series, scene | realisations | " + " | ".join(label for _, label, _ in KEYS) + " |")
    print("|---" * (len(KEYS) + 2) + "|")
    for g in summary:
        cells = ["%.3g (%.3g-%.3g)" % (g[k + "_mean"], g[k + "_min"], g[k + "_max"]) for k, _, _ in KEYS]
        print("| %s, %s | %d | %s |" % (g["series"], g["scene"], g["realisations"], " | ".join(cells)))
    for r in rows:
        if r["scene"] != "paper":
            print("%s %s seed %d: C / paired paper C = %.3f" % (r["series"], r["scene"], r["seed"], r["celerity_over_paired_paper"]))

    if name != "scenes" or not plot_lib.have_matplotlib("the celerity figure"):
        return
    import matplotlib.pyplot as plt  # the Agg backend: set by have_matplotlib
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for k, scene in enumerate(sorted({r["scene"] for r in rows})):
        pts = [r for r in rows if r["scene"] == scene]
        ax.plot([r["theta_imposed"] for r in pts], [r["celerity"] for r in pts], "os"[k % 2], ms=6, alpha=0.8,
                label="reduced pile, scene " + scene + " (each realisation)")
    plot_lib.plot_celerity_references(ax)
    ax.set_yscale("log")
    ax.set_xlabel("Shields number of the flow imposed on the pile (spin-up u*)")
    ax.set_ylabel("celerity C (mm/s)")
    ax.set_title("dune celerity against the Shields number")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "celerity_vs_shields.png"), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    main(*sys.argv[1:])
