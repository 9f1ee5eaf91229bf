#!/usr/bin/env python3
"""Collects lesdem-bedload runs (RUNS/<series>/ub*/summary.json) into the model's transport
law: a CSV and JSON of (series, u_bulk, theta_bed, q*, errors, cost) and a PNG of q* against
theta beside Meyer-Peter & Mueller, Wong & Parker, Cheng, a fit q* = a (theta - theta_c)^1.5
per series, and the crest fluxes the barchans carry (this model's and the paper's); copies
each run's own bedload.png as <series>_ub<U>_timeseries.png.

    /usr/bin/python3 scripts/bedload_report.py RUNS OUT_DIR
"""
import csv
import glob
import json
import math
import os
import shutil
import sys


def laws(theta, theta_c):
    mpm = 8 * (theta - 0.047) ** 1.5 if theta > 0.047 else 0.0
    wp = 3.97 * (theta - 0.0495) ** 1.5 if theta > 0.0495 else 0.0
    wps = 3.97 * (theta - theta_c) ** 1.5 if theta > theta_c else 0.0
    ch = 13 * theta ** 1.5 * math.exp(-0.05 / theta ** 1.5) if theta > 0 else 0.0
    return mpm, wp, wps, ch


# Display names of the series folders scripts/bedload-study writes (LESDEM_BEDLOAD_TAG).
NAMES = {"base": "base", "coarse": "coarse grid", "rolling0": "no rolling resistance", "wide": "box 1.5 x wider and longer",
         "lift": "with Saffman-Mei lift"}


def main(runs, out_dir):
    rows = []
    for f in sorted(glob.glob(os.path.join(runs, "*", "ub*", "summary.json"))):
        s = json.load(open(f))
        series = os.path.basename(os.path.dirname(os.path.dirname(f)))
        # The lid's mean stress over the averaged frames: in a minimal channel the turbulence
        # can live on one wall only; a bed that carries less stress than the smooth lid sits
        # under a (nearly) laminar layer and is not fitted.
        ts = list(csv.DictReader(open(os.path.join(os.path.dirname(f), "bedload_timeseries.csv"))))
        t_end = float(ts[-1]["t"])
        lid = [float(r["lid_tau"]) for r in ts if float(r["t"]) >= t_end - s["averaged_seconds"] - 1e-9]
        lid_tau = sum(lid) / len(lid)
        rows.append({"series": series, "grid": s["grid"], "u_bulk": s["u_bulk"], "theta_bed": s["theta_bed"],
                     "theta_bed_stderr": s["theta_bed_stderr"], "q_star": s["q_star"], "q_star_stderr": s["q_star_stderr"],
                     "moving_fraction": s["moving_fraction"], "q_star_wong_parker": s["q_star_wong_parker"],
                     "q_star_cheng": s["q_star_cheng"], "theta_c_soulsby": s["theta_c_soulsby"],
                     "averaged_seconds": s["averaged_seconds"], "seconds_per_simulated_second": s["seconds_per_simulated_second"],
                     "lid_tau": lid_tau, "bed_over_lid_stress": s["tau_bed"] / lid_tau})
    if not rows:
        sys.exit("bedload_report: no runs under " + runs)
    # q* = a (theta - theta_c)^1.5 fitted per series (q*^(2/3) is linear in theta).
    fits = {}
    for series in sorted({r["series"] for r in rows}):
        pts = [(r["theta_bed"], r["q_star"] ** (2.0 / 3.0)) for r in rows
               if r["series"] == series and r["q_star"] > 0 and r["bed_over_lid_stress"] >= 1.0]
        if len(pts) >= 3:
            n = len(pts)
            mx, my = sum(p[0] for p in pts) / n, sum(p[1] for p in pts) / n
            b = sum((p[0] - mx) * (p[1] - my) for p in pts) / sum((p[0] - mx) ** 2 for p in pts)
            fits[series] = {"a": b ** 1.5, "theta_c": mx - my / b}
            fits[series]["theta_for_q_star_0.1"] = fits[series]["theta_c"] + (0.1 / fits[series]["a"]) ** (2.0 / 3.0)
            fits[series]["theta_for_q_star_0.34"] = fits[series]["theta_c"] + (0.34 / fits[series]["a"]) ** (2.0 / 3.0)
            print("fit %s: q* = %.2f (theta - %.4f)^1.5; q* = 0.1 at theta %.3f, 0.34 at %.3f" % (
                series, fits[series]["a"], fits[series]["theta_c"], fits[series]["theta_for_q_star_0.1"],
                fits[series]["theta_for_q_star_0.34"]))
    for r in rows:
        r["fit"] = fits.get(r["series"])
    os.makedirs(out_dir, exist_ok=True)
    # Each run's own figure (bedload.png: q* and theta against time) beside the law.
    for f in sorted(glob.glob(os.path.join(runs, "*", "ub*", "bedload.png"))):
        run_dir = os.path.dirname(f)
        name = "%s_%s_timeseries.png" % (os.path.basename(os.path.dirname(run_dir)), os.path.basename(run_dir))
        tmp = os.path.join(out_dir, name + ".tmp")
        shutil.copyfile(f, tmp)
        os.replace(tmp, os.path.join(out_dir, name))
    tmp = os.path.join(out_dir, "bedload_law.csv.tmp")
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=[k for k in rows[0].keys() if k != "fit"], extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, os.path.join(out_dir, "bedload_law.csv"))
    tmp = os.path.join(out_dir, "bedload_law.json.tmp")
    with open(tmp, "w") as fh:
        json.dump({"runs": [{k: v for k, v in r.items() if k != "fit"} for r in rows], "fits": fits}, fh, indent=1)
    os.replace(tmp, os.path.join(out_dir, "bedload_law.json"))
    for r in rows:
        print("%-8s %-9s u_b %.3f  theta %.4f +- %.4f  q* %.4f +- %.4f  (Wong-Parker %.4f, Cheng %.4f)  moving %.3f  bed/lid %.2f  %.0f s/s"
              % (r["series"], r["grid"], r["u_bulk"], r["theta_bed"], r["theta_bed_stderr"] or 0, r["q_star"],
                 r["q_star_stderr"] or 0, r["q_star_wong_parker"], r["q_star_cheng"], r["moving_fraction"],
                 r["bed_over_lid_stress"], r["seconds_per_simulated_second"]))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("bedload_report: matplotlib missing, PNG skipped")
        return
    theta_c = rows[0]["theta_c_soulsby"]
    th = [0.02 + 0.0005 * k for k in range(400)]
    fig, ax = plt.subplots(figsize=(10.5, 4.8))
    curves = [laws(t, theta_c) for t in th]
    ax.plot(th, [c[0] for c in curves], "k--", label="Meyer-Peter & Mueller (1948)")
    ax.plot(th, [c[1] for c in curves], "k-", label="Wong & Parker (2006)")
    ax.plot(th, [c[2] for c in curves], "k-.", label="Wong & Parker, Soulsby threshold %.3f" % theta_c)
    ax.plot(th, [c[3] for c in curves], "k:", label="Cheng (2002)")
    colour = {}
    for series in sorted({r["series"] for r in rows}):
        rs = [r for r in rows if r["series"] == series]
        for sel, mfc, lab in ((lambda r: r["bed_over_lid_stress"] >= 1.0, None, "lesdem, %s (%s)" % (NAMES.get(series, series), rs[0]["grid"])),
                              (lambda r: r["bed_over_lid_stress"] < 1.0, "white",
                               "lesdem, %s: bed stress < lid's (turbulence on the lid side; not fitted)" % series)):
            pick = [r for r in rs if sel(r)]
            if not pick:
                continue
            kw = {"mfc": mfc} if mfc else {}
            eb = ax.errorbar([r["theta_bed"] for r in pick], [max(r["q_star"], 1e-5) for r in pick],
                             xerr=[r["theta_bed_stderr"] or 0 for r in pick], yerr=[r["q_star_stderr"] or 0 for r in pick],
                             fmt="o", capsize=3, color=colour.get(series), label=lab, **kw)
            colour[series] = eb[0].get_color()
        if series in fits:
            f = fits[series]
            tt = [t for t in th if t > f["theta_c"]]
            ax.plot(tt, [f["a"] * (t - f["theta_c"]) ** 1.5 for t in tt], "-", lw=0.8, alpha=0.7,
                    color=colour.get(series), label="fit to %s: %.2f (theta - %.3f)^1.5" % (series, f["a"], f["theta_c"]))
    # What the dunes carry over their crests, q = phi C h_crest (validation-bedload.md).
    for q, txt in ((0.10, "crest flux of this model's dunes (0.10-0.12)"), (0.34, "crest flux the paper's t_c = 8 s implies")):
        ax.axhline(q, color="grey", lw=0.8, ls=(0, (4, 4)))
        ax.text(0.021, q * 1.12, txt, fontsize=7, color="grey")
    ax.set_yscale("log")
    ax.set_ylim(1e-4, 2)
    ax.set_xlim(0.02, max(0.12, max(r["theta_bed"] for r in rows) * 1.1))
    ax.set_xlabel(r"bed Shields number $\theta$")
    ax.set_ylabel(r"$q^* = q / \sqrt{(s-1) g d^3}$")
    ax.set_title("Flat-bed transport law of the barchan scene (d = 0.5 mm, Ga = 43)")
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    tmp = os.path.join(out_dir, "bedload_law.tmp.png")
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, os.path.join(out_dir, "bedload_law.png"))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
