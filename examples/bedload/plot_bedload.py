# SPDX-License-Identifier: MIT
"""Figure of a lesdem-bedload run: the flux q* and the bed's Shields number against time
after the release (instantaneous; the shaded part is averaged), with the run's means and
the empirical laws' q* at the mean theta.

usage: /usr/bin/python3 plot_bedload.py OUT_DIR [SCRIPTS_DIR]   (SCRIPTS_DIR: where plot_lib.py is; default ../../scripts)
"""
import json
import os
import sys

sys.path.insert(0, sys.argv[2] if len(sys.argv) > 2 else
                os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import plot_lib as pl  # noqa: E402


def main(argv):
    out, plt = pl.start_plot_script(argv, __doc__, "bed-load figure")
    s = json.load(open(os.path.join(out, "summary.json")))
    d = pl.read_csv(os.path.join(out, "bedload_timeseries.csv"))
    t_skip = d["t"][-1] - s["averaged_seconds"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5.2), sharex=True)
    a1.plot(d["t"], d["q_star"], "-", lw=0.8, label="q* (instantaneous)")
    a1.axhline(s["q_star"], color="k", lw=1.2, label="mean %.4f +- %.4f" % (s["q_star"], s["q_star_stderr"] or 0))
    for key, ls, lab in (("q_star_wong_parker", "--", "Wong & Parker"), ("q_star_cheng", ":", "Cheng"), ("q_star_mpm", "-.", "MPM")):
        a1.axhline(s[key], color="grey", ls=ls, lw=1, label="%s at mean theta: %.4f" % (lab, s[key]))
    a1.set_ylabel(r"$q^* = q / \sqrt{(s-1) g d^3}$")
    a2.plot(d["t"], d["theta_bed"], "-", lw=0.6, color="tab:red", label=r"$\theta$ (instantaneous driving gradient)")
    a2.axhline(s["theta_bed"], color="k", lw=1.2, label="mean %.4f +- %.4f" % (s["theta_bed"], s["theta_bed_stderr"] or 0))
    a2.set_ylabel(r"bed $\theta$")
    a2.set_xlabel("t after release, s")
    for a in (a1, a2):
        a.axvspan(t_skip, d["t"][-1], color="tab:green", alpha=0.08)
        a.grid(alpha=0.3)
        a.legend(fontsize=7, loc="upper right")
    fig.suptitle("lesdem-bedload %s: u_b = %.3g m/s, %d grains, grid %s" % (s["preset"], s["u_bulk"], s["grains"], s["grid"]), fontsize=10)
    fig.tight_layout()
    tmp = os.path.join(out, "bedload.tmp.png")
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, os.path.join(out, "bedload.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
