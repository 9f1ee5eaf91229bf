#!/usr/bin/env python3
"""Collects paper-size barchan runs at different Shields numbers (each a lesdem-barchan output
directory with its summary.json, or a summary.json itself) into the celerity against the
Shields number of the flow imposed on the pile (theta = u*^2 / ((rho_p / rho_f - 1) g d), u*
the spin-up's), one series per grid and length of run:

    /usr/bin/python3 scripts/barchan_ctheta_report.py OUT_DIR RUN...

writes OUT_DIR/paper_size_ctheta.{csv,json}, prints the table and, with matplotlib, plots
OUT_DIR/paper_size_ctheta.png: the runs beside the paper's case 1 (implied C) and this model's
earlier 11 s run of the paper-size pile.
"""
import csv
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_lib  # noqa: E402

COLUMNS = ["run", "preset", "grid", "u_bulk", "u_tau_spinup", "theta_imposed", "shields_measured", "simulated_time", "celerity_mm_s",
           "celerity_stderr_mm_s", "t_c", "L_eq_over_Ldrag", "W_eq_over_Ldrag", "Lh_eq_over_Ldrag", "grains_final",
           "seconds_per_simulated_second"]


def row_of(run):
    path = run if run.endswith(".json") else os.path.join(run, "summary.json")
    s = json.load(open(path))
    p = s["parameters"]
    rho_f = p.get("rho_f", 1000.0)
    ut = s["u_tau_spinup"]
    theta = ut * ut / ((p["rho_p"] / rho_f - 1.0) * 9.81 * p["d"])
    return {"run": os.path.basename(os.path.normpath(run)), "preset": s["preset"], "grid": "%d x %d x %d" % (p["nx"], p["ny"], p["nz"]),
            "u_bulk": p["u_bulk"], "u_tau_spinup": ut,
            "theta_imposed": theta, "shields_measured": s["shields_measured"], "simulated_time": s["simulated_time"],
            "celerity_mm_s": 1e3 * s["celerity"], "celerity_stderr_mm_s": 1e3 * s["celerity_stderr"], "t_c": s["t_c"],
            "L_eq_over_Ldrag": s["L_eq_over_Ldrag"], "W_eq_over_Ldrag": s["W_eq_over_Ldrag"], "Lh_eq_over_Ldrag": s["Lh_eq_over_Ldrag"],
            "grains_final": s["grains_final"], "seconds_per_simulated_second": s["seconds_per_simulated_second"]}


def main(out_dir, runs):
    rows = [row_of(r) for r in runs]
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "paper_size_ctheta.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    json.dump(rows, open(os.path.join(out_dir, "paper_size_ctheta.json"), "w"), indent=1)
    print("| run | grid | flow (s) | theta (spin-up u*) | theta measured | C (mm/s) | t_c (s) | L / W / L_h (L_drag) | grains left | wall s per simulated s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %s | %.2f | %.4f | %.4f | %.2f +- %.2f | %.1f | %.1f / %.1f / %.1f | %d | %.0f |" % (
            r["run"], r["grid"], r["simulated_time"], r["theta_imposed"], r["shields_measured"], r["celerity_mm_s"], r["celerity_stderr_mm_s"], r["t_c"],
            r["L_eq_over_Ldrag"], r["W_eq_over_Ldrag"], r["Lh_eq_over_Ldrag"], r["grains_final"], r["seconds_per_simulated_second"]))
    if not plot_lib.have_matplotlib("the celerity figure"):
        return
    import matplotlib.pyplot as plt  # the Agg backend: set by have_matplotlib
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    series = sorted({(r["grid"], round(r["simulated_time"], 1)) for r in rows})
    for k, (grid, dur) in enumerate(series):
        pts = [r for r in rows if r["grid"] == grid and round(r["simulated_time"], 1) == dur]
        ax.errorbar([r["theta_imposed"] for r in pts], [r["celerity_mm_s"] for r in pts], yerr=[r["celerity_stderr_mm_s"] for r in pts],
                    fmt="os^v"[k % 4], ms=7, capsize=3, label="this model, paper-size pile, %s cells, first %.1f s of flow" % (grid, dur))
        for r in pts:
            ax.annotate(r["preset"], (r["theta_imposed"], r["celerity_mm_s"]), textcoords="offset points", xytext=(6, 4), fontsize=7)
    plot_lib.plot_celerity_references(ax)
    ax.set_yscale("log")
    ax.set_xlabel("Shields number of the flow imposed on the pile (spin-up u*)")
    ax.set_ylabel("celerity C (mm/s)")
    ax.set_title("paper-size barchan: celerity against the Shields number")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "paper_size_ctheta.png"), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
