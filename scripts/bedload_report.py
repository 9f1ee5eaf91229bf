#!/usr/bin/env python3
"""Collects lesdem-bedload runs (RUNS/<series>/ub*/summary.json) into the model's transport
law: a CSV and JSON of (series, u_bulk, theta_bed, q*, errors, cost) and a PNG of q* against
theta beside Meyer-Peter & Mueller, Wong & Parker, Cheng, and the flux a barchan of the
paper's celerity needs.

    /usr/bin/python3 scripts/bedload_report.py RUNS OUT_DIR
"""
import csv
import glob
import json
import math
import os
import sys


def laws(theta, theta_c):
    mpm = 8 * (theta - 0.047) ** 1.5 if theta > 0.047 else 0.0
    wp = 3.97 * (theta - 0.0495) ** 1.5 if theta > 0.0495 else 0.0
    wps = 3.97 * (theta - theta_c) ** 1.5 if theta > theta_c else 0.0
    ch = 13 * theta ** 1.5 * math.exp(-0.05 / theta ** 1.5) if theta > 0 else 0.0
    return mpm, wp, wps, ch


def main(runs, out_dir):
    rows = []
    for f in sorted(glob.glob(os.path.join(runs, "*", "ub*", "summary.json"))):
        s = json.load(open(f))
        series = os.path.basename(os.path.dirname(os.path.dirname(f)))
        rows.append({"series": series, "grid": s["grid"], "u_bulk": s["u_bulk"], "theta_bed": s["theta_bed"],
                     "theta_bed_stderr": s["theta_bed_stderr"], "q_star": s["q_star"], "q_star_stderr": s["q_star_stderr"],
                     "moving_fraction": s["moving_fraction"], "q_star_wong_parker": s["q_star_wong_parker"],
                     "q_star_cheng": s["q_star_cheng"], "theta_c_soulsby": s["theta_c_soulsby"],
                     "averaged_seconds": s["averaged_seconds"], "seconds_per_simulated_second": s["seconds_per_simulated_second"]})
    if not rows:
        sys.exit("bedload_report: no runs under " + runs)
    os.makedirs(out_dir, exist_ok=True)
    tmp = os.path.join(out_dir, "bedload_law.csv.tmp")
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, os.path.join(out_dir, "bedload_law.csv"))
    tmp = os.path.join(out_dir, "bedload_law.json.tmp")
    with open(tmp, "w") as fh:
        json.dump(rows, fh, indent=1)
    os.replace(tmp, os.path.join(out_dir, "bedload_law.json"))
    for r in rows:
        print("%-8s %-9s u_b %.3f  theta %.4f +- %.4f  q* %.4f +- %.4f  (Wong-Parker %.4f, Cheng %.4f)  moving %.3f  %.0f s/s"
              % (r["series"], r["grid"], r["u_bulk"], r["theta_bed"], r["theta_bed_stderr"] or 0, r["q_star"],
                 r["q_star_stderr"] or 0, r["q_star_wong_parker"], r["q_star_cheng"], r["moving_fraction"],
                 r["seconds_per_simulated_second"]))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("bedload_report: matplotlib missing, PNG skipped")
        return
    theta_c = rows[0]["theta_c_soulsby"]
    th = [0.02 + 0.0005 * k for k in range(400)]
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    curves = [laws(t, theta_c) for t in th]
    ax.plot(th, [c[0] for c in curves], "k--", label="Meyer-Peter & Mueller (1948)")
    ax.plot(th, [c[1] for c in curves], "k-", label="Wong & Parker (2006)")
    ax.plot(th, [c[2] for c in curves], "k-.", label="Wong & Parker, Soulsby threshold %.3f" % theta_c)
    ax.plot(th, [c[3] for c in curves], "k:", label="Cheng (2002)")
    for series in sorted({r["series"] for r in rows}):
        rs = [r for r in rows if r["series"] == series]
        ax.errorbar([r["theta_bed"] for r in rs], [max(r["q_star"], 1e-5) for r in rs],
                    xerr=[r["theta_bed_stderr"] or 0 for r in rs], yerr=[r["q_star_stderr"] or 0 for r in rs],
                    fmt="o", capsize=3, label="lesdem, %s (%s)" % (series, rs[0]["grid"]))
    ax.set_yscale("log")
    ax.set_ylim(1e-4, 2)
    ax.set_xlim(0.02, max(0.12, max(r["theta_bed"] for r in rows) * 1.1))
    ax.set_xlabel(r"bed Shields number $\theta$")
    ax.set_ylabel(r"$q^* = q / \sqrt{(s-1) g d^3}$")
    ax.set_title("Flat-bed transport law of the barchan scene (d = 0.5 mm, Ga = 43)")
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    tmp = os.path.join(out_dir, "bedload_law.tmp.png")
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, os.path.join(out_dir, "bedload_law.png"))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
