# SPDX-License-Identifier: MIT
"""Figures of a lesdem-barchan run, mirroring the paper's (Alvarez & Franklin 2020):
top views (Fig. 3), L/W/L_h vs t/t_c (Figs. 4-5), trajectories of horn grains (Fig. 9),
PDFs of their initial radius and angle (Figs. 10-11) and travel distances (Fig. 12),
granular flux (Fig. 13), resultant force on a tracked grain (Fig. 14) and its PDFs per
plane (Fig. 15), plus the settled pile's profile.

usage: /usr/bin/python3 plot_barchan.py OUT_DIR [SCRIPTS_DIR]   (SCRIPTS_DIR: where plot_lib.py is; default ../../scripts)
"""
import glob
import json
import os
import re
import sys

sys.path.insert(0, sys.argv[2] if len(sys.argv) > 2 else
                os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import plot_lib as pl  # noqa: E402


def main(argv):
    out, plt = pl.start_plot_script(argv, __doc__, "barchan figures")
    import numpy as np

    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    par = s["parameters"]
    l_drag = par["rho_p"] / 1000.0 * par["d"]
    tc = s.get("t_c") or None
    thr = par["threshold"]
    made = []

    def rows(name):
        p = os.path.join(out, name)
        if not os.path.exists(p):
            return None
        d = pl.read_csv(p)
        return d if d and len(next(iter(d.values()))) > 0 else None

    # Fig. 3: top views, the pile then the run's bed maps, last one the final bed.
    beds = sorted(glob.glob(os.path.join(out, "bed_[0-9]*.vti")), key=lambda p: int(re.findall(r"(\d+)", os.path.basename(p))[0]))
    times = []
    pvd = os.path.join(out, "bed.pvd")
    if os.path.exists(pvd):
        times = [float(t) for t in re.findall(r'timestep="([0-9.eE+-]+)"', open(pvd).read())]
    pick = beds if len(beds) <= 5 else [beds[int(round(q * (len(beds) - 1) / 4))] for q in range(5)]
    sources = [os.path.join(out, "bed_pile.vti")] + pick
    titles = ["settled pile"]
    for p in pick:
        i = beds.index(p)
        t = times[i] if i < len(times) else float("nan")
        titles.append(f"t = {t:.2f} s" + (f" = {t / tc:.2f} t_c" if tc else ""))
    if pl.plot_height_maps(sources, os.path.join(out, "top_views.png"), threshold=thr, length_scale=1e-3, titles=titles):
        made.append("top_views.png")
    if pl.plot_height_map(os.path.join(out, "bed_final.vti"), os.path.join(out, "bed_final.png"), threshold=thr,
                          length_scale=1e-3, title="final bed"):
        made.append("bed_final.png")

    # Figs. 4-5: L, W, L_h over L_drag vs t / t_c.
    d = rows("dune_normalised.csv")
    if d is not None:
        xcol = "t_over_tc" if tc else "t"
        if pl.plot_time_series(os.path.join(out, "dune_normalised.csv"), xcol, ["L_over_Ldrag", "W_over_Ldrag", "Lh_over_Ldrag"],
                               os.path.join(out, "L_W_Lh.png"), xlabel="t / t_c" if tc else "t [s]", ylabel="length / L_drag",
                               labels=["L / L_drag", "W / L_drag", "L_h / L_drag"], markers=False):
            made.append("L_W_Lh.png")
    # Fig. 9: trajectories of horn grains about the initial pile.
    if rows("horn_trajectories.csv") is not None:
        if pl.plot_trajectories(os.path.join(out, "horn_trajectories.csv"), os.path.join(out, "trajectories.png"),
                                centre=(par["pile_x"], 0.5 * par["lz"]), radius=par["pile_radius"],
                                title="grains ending in the horns"):
            made.append("trajectories.png")
    # Figs. 10-12: PDFs of initial radius, angle histogram, travel distances.
    for name, xl, png in [("horn_radius_pdf.csv", "|r1 - rc| / R", "horn_radius_pdf.png"),
                          ("horn_dz_pdf.csv", "Delta_z / L_drag (path)", "horn_dz_pdf.png"),
                          ("horn_dx_pdf.csv", "Delta_x / L_drag (path)", "horn_dx_pdf.png"),
                          ("horn_ratio_pdf.csv", "Delta_z / Delta_x", "horn_ratio_pdf.png")]:
        if rows(name) is not None and pl.plot_curves(os.path.join(out, name), "x", ["pdf"], os.path.join(out, png), xlabel=xl):
            made.append(png)
    h = rows("horn_angle_hist.csv")
    if h is not None and float(np.sum(h["count"])) > 0:
        if pl.plot_histogram(os.path.join(out, "horn_angle_hist.csv"), "phi_deg", "frequency",
                             os.path.join(out, "horn_angle.png"), polar=True,
                             title="initial angle of horn grains (flow at 270 deg)"):
            made.append("horn_angle.png")
    def counts_plot(f, column, labels, ylabel, png):
        # Grains per counting interval through each plane or section against t / t_c.
        fig, ax = plt.subplots(figsize=(5.5, 3.8))
        tt = 0.5 * (f["t_start"] + f["t_end"])
        for q, label in enumerate(labels):
            ax.plot(tt / tc if tc else tt, f[f"{column}_{q}"], "o-", ms=3, mfc="none", label=label)
        ax.set_xlabel("t / t_c" if tc else "t [s]")
        ax.set_ylabel(f"{ylabel} per {par['flux_interval']:.3g} s")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, png), dpi=130)
        plt.close(fig)
        made.append(png)

    # Fig. 13: grains crossing the planes fixed in the channel per interval vs t / t_c.
    f = rows("flux.csv")
    if f is not None:
        counts_plot(f, "net", [f"x = {x * 1e3:.1f} mm" for x in s.get("flux_planes_x", [])], "grains crossing",
                    "flux.png")
    # Fig. 13 as the paper measures it: grains crossing cross sections that go with the dune.
    f = rows("section_flux.csv")
    fr = s.get("section_fractions_stoss_to_crest", [])
    if f is not None and fr:
        counts_plot(f, "down", [f"{x:.2g} of stoss toe to crest" for x in fr], "grains overtaking the section",
                    "section_flux.png")
    # Fig. 14: resultant force on the tracked grain.
    if rows("tracked_grain_force.csv") is not None:
        if pl.plot_time_series(os.path.join(out, "tracked_grain_force.csv"), "t", ["Fpx", "Fpz"],
                               os.path.join(out, "tracked_force.png"), ylabel="F_p [N]", labels=["F_px", "F_pz"],
                               markers=False, title="resultant force on a tracked grain"):
            made.append("tracked_force.png")
    # Fig. 15: PDFs of F_px and F_pz of grains crossing each plane.
    for comp in ("x", "z"):
        name = f"force_pdf_{comp}.csv"
        d = rows(name)
        if d is not None:
            cols = [c for c in d if c != "F"]
            labels = [f"x = {x * 1e3:.1f} mm" for x in s.get("flux_planes_x", [])][:len(cols)]
            if pl.plot_curves(os.path.join(out, name), "F", cols, os.path.join(out, f"force_pdf_{comp}.png"),
                              xlabel=f"F_p{comp} [N]", labels=labels or None):
                made.append(f"force_pdf_{comp}.png")
    # Fig. 15 as the paper measures it: the same PDFs at the sections that go with the dune.
    for comp in ("x", "z"):
        name = f"section_force_pdf_{comp}.csv"
        d = rows(name)
        if d is not None:
            cols = [c for c in d if c != "F"]
            labels = [f"{x:.2g} of stoss toe to crest" for x in fr][:len(cols)]
            if pl.plot_curves(os.path.join(out, name), "F", cols, os.path.join(out, f"section_force_pdf_{comp}.png"),
                              xlabel=f"F_p{comp} [N]", labels=labels or None):
                made.append(f"section_force_pdf_{comp}.png")
    # The settled pile's radial profile against the ideal cone of the same height.
    if rows("pile_profile.csv") is not None:
        if pl.plot_time_series(os.path.join(out, "pile_profile.csv"), "r_over_R", ["h_mean", "cone_h"],
                               os.path.join(out, "pile_profile.png"), y_scale=1e3, xlabel="r / R", ylabel="h [mm]",
                               labels=["settled pile (ring mean)", "cone of the same height"], markers=False):
            made.append("pile_profile.png")
    # Figs. 7-8: fixed-bed Reynolds stresses in the symmetry plane vs y_d / delta per station.
    fb = rows("fixed_bed_profiles.csv")
    if fb is not None:
        fig, axes = plt.subplots(1, 3, figsize=(11, 3.8), sharey=True)
        for st in np.unique(fb["station"]):
            sel = fb["station"] == st
            lab = f"x / L = {fb['x_over_L'][sel][0]:.1f}"
            for ax, col in zip(axes, ["uu_plus", "vv_plus", "minus_uv_plus"]):
                ax.plot(fb[col][sel], fb["y_d_over_delta"][sel], "o-", ms=3, mfc="none", label=lab)
        for ax, t in zip(axes, ["u'u' / u*^2", "v'v' / u*^2", "-u'v' / u*^2"]):
            ax.set_xlabel(t)
            ax.grid(alpha=0.3)
        axes[0].set_ylabel("y_d / delta")
        axes[0].legend(fontsize=7)
        fig.suptitle("fixed bed: symmetry plane, origin at the crest", fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fixed_bed_stresses.png"), dpi=130)
        plt.close(fig)
        made.append("fixed_bed_stresses.png")
    print("plot_barchan: wrote " + ", ".join(made))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
