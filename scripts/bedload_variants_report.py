#!/usr/bin/env python3
"""Collects the flat-bed variant runs of scripts/bedload-variants (RUNS/<variant>/ub<U>/summary.json)
into a table and a figure: each variant's bed Shields number and flux q* (+- the block standard
errors), its effective threshold theta_c,eff = theta - (q* / a)^(2/3) on the base law's
coefficient a = 2.47 (docs/validation-bedload.md), and its flux over the base law's at its own
theta. A variant moves the law when its theta_c,eff differs from the base runs' by more than
the two errors combined.

    /usr/bin/python3 scripts/bedload_variants_report.py RUNS OUT_DIR

writes OUT_DIR/variants.{csv,json} and, with matplotlib, OUT_DIR/variants.png.
"""
import csv
import glob
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_lib  # noqa: E402

A_LAW, THETA_C_LAW = 2.47, 0.046  # the base series' fit, docs/validation-bedload.md

LABELS = {
    "base": "base (this project's scene)",
    "cfdem": "CFDEM's choices together (scene=cfdem)",
    "held": "drag against the held fluid velocity",
    "divided01": "divided void fraction, eps >= 0.1",
    "centre01": "centre void fraction, eps >= 0.1",
    "interval4": "coupling interval 4x shorter",
    "rolling0": "no rolling resistance",
    "addedfluid": "added mass: fluid part only",
    "coulombtotal": "strict Coulomb limit",
    "base2021": "base, another realisation (seed 2021)",
    "base2022": "base, another realisation (seed 2022)",
}


def threshold(theta, theta_se, q, q_se):
    """theta_c,eff and its standard error (errors of theta and q* added in quadrature)."""
    x = max(q, 0.0) / A_LAW
    core = x ** (2.0 / 3.0)
    dcore = (2.0 / 3.0) * x ** (-1.0 / 3.0) * q_se / A_LAW if x > 0 else 0.0
    return theta - core, math.hypot(theta_se, dcore)


def main(runs, out_dir):
    rows = []
    for f in sorted(glob.glob(os.path.join(runs, "*", "ub*", "summary.json"))):
        s = json.load(open(f))
        name = os.path.basename(os.path.dirname(os.path.dirname(f)))
        tc, tc_se = threshold(s["theta_bed"], s["theta_bed_stderr"], s["q_star"], s["q_star_stderr"])
        law = A_LAW * max(s["theta_bed"] - THETA_C_LAW, 0.0) ** 1.5
        rows.append({"variant": name, "label": LABELS.get(name, name), "u_bulk": s["u_bulk"],
                     "scene": s.get("scene", "paper"), "void_fraction": s.get("void_fraction", "kernel"),
                     "min_void_fraction": s.get("min_void_fraction", 0.3), "drag_response": s.get("drag_response", "parcel"),
                     "added_mass": s.get("added_mass", "full"), "coulomb_limit": s.get("coulomb_limit", "spring"),
                     "rolling": s.get("rolling", 0.05), "cfl": s.get("cfl", 0.5),
                     "theta_bed": s["theta_bed"], "theta_bed_stderr": s["theta_bed_stderr"],
                     "q_star": s["q_star"], "q_star_stderr": s["q_star_stderr"],
                     "theta_c_eff": tc, "theta_c_eff_stderr": tc_se,
                     "q_star_over_base_law": s["q_star"] / law if law > 0 else float("nan"),
                     "moving_fraction": s["moving_fraction"],
                     "seconds_per_simulated_second": s["seconds_per_simulated_second"], "threads": s.get("threads", 0)})
    if not rows:
        sys.exit("bedload_variants_report: no runs under " + runs)
    # The same build's base run at the same bulk velocity is each variant's reference.
    base = {r["u_bulk"]: r for r in rows if r["variant"] == "base"}
    for r in rows:
        b = base.get(r["u_bulk"])
        r["theta_c_shift"] = r["theta_c_eff"] - b["theta_c_eff"] if b else float("nan")
        r["theta_c_shift_stderr"] = math.hypot(r["theta_c_eff_stderr"], b["theta_c_eff_stderr"]) if b else float("nan")
        r["q_star_over_base_run"] = r["q_star"] / b["q_star"] if b and b["q_star"] > 0 else float("nan")
        r["verdict"] = ("reference" if r["variant"] == "base" else
                        "no base run" if not b else
                        "moves the law" if abs(r["theta_c_shift"]) > r["theta_c_shift_stderr"] else "within the error")
    os.makedirs(out_dir, exist_ok=True)
    keys = list(rows[0].keys())
    with open(os.path.join(out_dir, "variants.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(out_dir, "variants.json"), "w") as fh:
        json.dump({"law": {"a": A_LAW, "theta_c": THETA_C_LAW}, "runs": rows}, fh, indent=1)
    for r in rows:
        print("%-13s u_b %.2f  theta %.4f +- %.4f  q* %.5f +- %.5f  theta_c,eff %.4f +- %.4f  shift %+.4f +- %.4f  q*/base run %.2f  %s"
              % (r["variant"], r["u_bulk"], r["theta_bed"], r["theta_bed_stderr"], r["q_star"], r["q_star_stderr"],
                 r["theta_c_eff"], r["theta_c_eff_stderr"], r["theta_c_shift"], r["theta_c_shift_stderr"],
                 r["q_star_over_base_run"], r["verdict"]))
    if not plot_lib.have_matplotlib("the variants figure"):
        return
    import matplotlib.pyplot as plt  # the Agg backend: set by have_matplotlib
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
    th = [0.046 + 0.0005 * k for k in range(1, 101)]
    ax.plot(th, [A_LAW * (t - THETA_C_LAW) ** 1.5 for t in th], "k-", lw=1, label="base law 2.47 (theta - 0.046)^1.5")
    markers = "osD^v<>ph*"
    names = sorted({r["variant"] for r in rows}, key=lambda n: (n != "base", n))
    for k, n in enumerate(names):
        pts = [r for r in rows if r["variant"] == n]
        ax.errorbar([r["theta_bed"] for r in pts], [r["q_star"] for r in pts], xerr=[r["theta_bed_stderr"] for r in pts],
                    yerr=[r["q_star_stderr"] for r in pts], fmt=markers[k % len(markers)], capsize=3, label=LABELS.get(n, n))
    ax.set_xlabel("bed Shields number theta")
    ax.set_ylabel("q* = q / sqrt((s-1) g d^3)")
    ax.set_yscale("log")
    ax.set_title("flat-bed flux of each coupling choice")
    ax.legend(fontsize=7)
    ys = list(range(len(rows)))
    srt = sorted(rows, key=lambda r: (r["u_bulk"], r["variant"] != "base", r["variant"]))
    bx.errorbar([r["theta_c_eff"] for r in srt], ys, xerr=[r["theta_c_eff_stderr"] for r in srt], fmt="o", capsize=3)
    bx.set_yticks(ys)
    bx.set_yticklabels(["%s, u_b %.2f" % (LABELS.get(r["variant"], r["variant"]), r["u_bulk"]) for r in srt], fontsize=7)
    for u, b in sorted(base.items()):
        kw = {"color": "0.85"} if u == min(base) else {"color": "0.6", "fill": False, "hatch": "//", "lw": 0}
        bx.axvspan(b["theta_c_eff"] - b["theta_c_eff_stderr"], b["theta_c_eff"] + b["theta_c_eff_stderr"],
                   label="base run +- its error, u_b %.2f" % u, **kw)
    bx.axvline(0.040, color="r", ls="--", lw=1, label="the paper's case 1: theta = 0.040")
    if base:
        b0 = base[min(base)]["theta_c_eff"]
        bx.axvline(0.75 * b0, color="b", ls=":", lw=1.2, label="25 % lower threshold: ~ what a 4x celerity needs")
    bx.set_xlabel("effective threshold theta - (q* / 2.47)^(2/3)")
    bx.legend(fontsize=6, loc="lower left", framealpha=0.9)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "variants.png"), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
