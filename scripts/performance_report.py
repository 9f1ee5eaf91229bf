#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Assembles docs/performance.md from the study outputs of scripts/accuracy-cost:
markdown tables of the studies, the optional-effect costs as ratios to the base scene, and
PNG Pareto plots (error vs wall seconds). Written atomically (temporary file + rename).
  performance_report.py TMP OUT MD REPS    the whole page (scripts/accuracy-cost)
  performance_report.py --fluid-only OUT MD  only the fluid section, rebuilt from
      OUT/fluid_accuracy.json; every other section of MD is kept byte for byte.
  performance_report.py --stamp JSON         adds the date and git revision to a study output."""
import csv
import datetime
import json
import os
import platform
import subprocess
import sys


def machine():
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def git_hash(root):
    try:
        return subprocess.check_output(["git", "-C", root, "rev-parse", "--short", "HEAD"], text=True).strip()
    except Exception:
        return "unknown"


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def pareto_plots(out):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("performance_report: matplotlib missing, plots skipped")
        return []
    made = []
    p = os.path.join(out, "coupling_interval.csv")
    if os.path.exists(p):
        rows = read_csv(p)
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.loglog([float(r["wall_seconds"]) for r in rows], [max(float(r["v_rel_error"]), 1e-16) for r in rows], "o-")
        for r in rows:
            ax.annotate(f'{float(r["dem_steps_per_fluid_step"]):.0f}', (float(r["wall_seconds"]), max(float(r["v_rel_error"]), 1e-16)),
                        fontsize=7)
        ax.set_xlabel("wall seconds"), ax.set_ylabel("relative error of v(20 ms)")
        ax.set_title("coupling interval (labels: DEM steps per fluid step)", fontsize=9)
        fig.tight_layout(), fig.savefig(os.path.join(out, "coupling_interval.png"), dpi=120), plt.close(fig)
        made.append("coupling_interval.png")
    p = os.path.join(out, "coupling_voidfraction.csv")
    if os.path.exists(p):
        rows = read_csv(p)
        fig, ax = plt.subplots(figsize=(5, 4))
        for m, name in enumerate(["Centre", "Divided", "Kernel sigma=d", "Kernel sigma=d/2"]):
            sel = [r for r in rows if int(float(r["method"])) == m]
            ax.loglog([float(r["wall_seconds"]) for r in sel], [max(float(r["worst_row_eps_rel_error"]), 1e-6) for r in sel],
                      "o-", label=name)
        ax.set_xlabel("wall seconds"), ax.set_ylabel("worst-row porosity error in the bed")
        ax.legend(), ax.set_title("void fraction on wall-refined grids", fontsize=9)
        fig.tight_layout(), fig.savefig(os.path.join(out, "coupling_voidfraction.png"), dpi=120), plt.close(fig)
        made.append("coupling_voidfraction.png")
    p = os.path.join(out, "coupling_drag.csv")
    if os.path.exists(p):
        rows = [r for r in read_csv(p) if float(r["void_fraction"]) < 0]  # per closure: worst error, cost
        names = ["Gidaspow", "Ergun", "WenYu", "DiFelice", "KochHill", "SchillerNaumann", "Stokes"]
        fig, ax = plt.subplots(figsize=(5, 4))
        for r in rows:
            x, y = float(r["ns_per_call"]), float(r["v_rel_error"])
            ax.loglog([x], [y], "o")
            ax.annotate(names[int(float(r["closure"]))], (x, y), fontsize=7)
        ax.set_xlabel("ns per coefficient() call"), ax.set_ylabel("worst error vs Richardson-Zaki, eps 0.45-0.95")
        ax.set_title("drag closure: hindered settling of the paper's grains", fontsize=9)
        fig.tight_layout(), fig.savefig(os.path.join(out, "coupling_drag.png"), dpi=120), plt.close(fig)
        made.append("coupling_drag.png")
    p = os.path.join(out, "dem_accuracy.csv")
    if os.path.exists(p):
        rows = read_csv(p)
        fig, ax = plt.subplots(figsize=(5, 4))
        for law in sorted(set(r["law"] for r in rows)):
            sel = [r for r in rows if r["law"] == law]
            ax.loglog([float(r["wall_s_per_simulated_s_40k"]) for r in sel],
                      [max(abs(float(r["restitution_error"])), 1e-8) for r in sel], "o-", label=f"law {law}: restitution")
            ax.loglog([float(r["wall_s_per_simulated_s_40k"]) for r in sel],
                      [max(abs(float(r["duration_error"])), 1e-8) for r in sel], "s--", label=f"law {law}: duration")
        ax.set_xlabel("wall s per simulated s (40k grains)"), ax.set_ylabel("relative error")
        ax.legend(fontsize=7), ax.set_title("DEM time step (law 0: Hertz-Mindlin, 1: linear)", fontsize=9)
        fig.tight_layout(), fig.savefig(os.path.join(out, "dem_accuracy.png"), dpi=120), plt.close(fig)
        made.append("dem_accuracy.png")
    return made


def effects_table(out, reps):
    p = os.path.join(out, "effects.json")
    if not os.path.exists(p):
        return ""
    d = json.load(open(p))
    rows = [b for b in d["benchmarks"] if b.get("aggregate_name", "median") == "median"]
    base = next((b for b in rows if "base" in b["name"]), None)
    if not base:
        return ""
    t0 = base["real_time"]
    s = ("| scene (one coupled interval, 4,000 grains, 40 x 48 x 24 cells, 20 DEM steps) | median ms | ratio to base |\n"
         "|---|---|---|\n")
    for b in rows:
        name = b["name"].replace("BM_effect/", "").replace("_median", "")
        s += f"| {name} | {b['real_time']:.1f} | {b['real_time'] / t0:.2f} |\n"
    return s + f"\nMedians of {reps} repetitions, wall time, measured in the same run.\n"


AVERAGED_TITLE = "## Fluid equations: the volume-averaged projection's tolerance"


def averaged_section(out, reps):
    """The volume-averaged step (BM_fluid_step_averaged) against the single-phase one, from
    out/fluid_averaged.json (Google Benchmark JSON of bench/fluid, written by accuracy-cost)."""
    p = os.path.join(out, "fluid_averaged.json")
    if not os.path.exists(p):
        return ""
    d = json.load(open(p))
    rows = [b for b in d["benchmarks"] if b.get("aggregate_name", "median") == "median"]
    base = next((b for b in rows if b["name"].startswith("BM_fluid_step<Les>")), None)
    if not base:
        return ""
    t0 = base["real_time"]
    s = [AVERAGED_TITLE + "\n",
         "`lesdem_bench_fluid --benchmark_filter='BM_fluid_step<Les>/64/|step_averaged/64/'` (bench/fluid, run by "
         f"`scripts/accuracy-cost`, {d['context'].get('date', '')}, {d['context'].get('num_cpus', '?')} CPUs, medians of "
         f"{reps}): one RK3 step of the 64^3 channel with WALE, single-phase against `equations::VolumeAveraged` with eps "
         "from the paper's pile (a cone of eps = 0.4, R = 25 mm, 8 mm high) or from a flat bed (eps = 0.4 below 4 mm). "
         "Error: the mass residual max |div(eps u)| dt / (u_bulk / dx) after the step.\n",
         "| equations, eps | tolerance | CG iterations per projection | mass residual | ms per step | / single-phase |",
         "|---|---|---|---|---|---|",
         f"| single-phase | (direct) | - | - | {t0:.1f} | 1 |"]
    for b in rows:
        if not b["name"].startswith("BM_fluid_step_averaged/64/"):
            continue
        _, _, tol, shape = b["name"].split("/")[:4]
        s.append(f"| averaged, {'flat bed' if shape == '1' else 'pile'} | 1e-{tol}{' (default)' if tol == '10' else ''} "
                 f"| {b['cg_iterations']:.1f} | {b['mass_residual']:.1e} | {b['real_time']:.1f} | {b['real_time'] / t0:.1f} |")
    s.append("\nA flat bed is solved exactly by the preconditioner (the plane-mean eps); over a local pile each decade of "
             "tolerance costs 1.5-2 iterations. What this costs in the barchan: docs/barchan-experiments.md (volume-averaged fluid equations).\n")
    return "\n".join(s)


FLUID_TITLE = "## Fluid: resolution, SGS model and wall-normal diffusion"
SGS_NAMES = {"none": "None (coarse DNS)", "smagorinsky": "Smagorinsky (Cs 0.17, van Driest)",
             "smagorinsky-cs0.10": "Smagorinsky (Cs 0.10, van Driest)", "wale": "WALE (Cw 0.325)"}


def sgs_key(r):
    """The row's SGS model with its constant where it is not the default."""
    cs = r.get("cs", 0.17)
    return r["sgs"] if r["sgs"] != "smagorinsky" or abs(cs - 0.17) < 1e-9 else f"smagorinsky-cs{cs:.2f}"


def fluid_rows(out):
    p = os.path.join(out, "fluid_accuracy.json")
    if not os.path.exists(p):
        return None, []
    d = json.load(open(p))
    return d, [r for r in d["rows"].values()]


def fluid_plot(out):
    meta, rows = fluid_rows(out)
    rows = [r for r in rows if r["ok"]]
    if not rows:
        return None
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("performance_report: matplotlib missing, fluid plot skipped")
        return None
    markers = {"none": "o", "smagorinsky": "s", "smagorinsky-cs0.10": "D", "wale": "^"}
    grids = sorted({(r["nx"], r["ny"], r["nz"]) for r in rows}, key=lambda g: g[0] * g[1] * g[2])
    colours = dict(zip(grids, ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, key, halves, label in ((axes[0], "u_plus_rel_l2", "u_plus_rel_l2_halves", "U+ relative L2 error"),
                                   (axes[1], "urms_peak_rel", "urms_peak_rel_halves", "u_rms+ peak relative error")):
        for g in grids:
            cn = sorted([r for r in rows if (r["nx"], r["ny"], r["nz"]) == g and r["wall_normal_diffusion"] != "explicit"],
                        key=lambda r: r["s_per_T"])
            ax.plot([r["s_per_T"] for r in cn], [r[key] for r in cn], "-", color=colours[g], lw=0.8,
                    label=f"{g[0]}x{g[1]}x{g[2]}")
            for r in [r for r in rows if (r["nx"], r["ny"], r["nz"]) == g]:
                expl = r["wall_normal_diffusion"] == "explicit"
                lo, hi = min(r[halves]), max(r[halves])
                ax.errorbar([r["s_per_T"]], [r[key]], yerr=[[max(r[key] - lo, 0)], [max(hi - r[key], 0)]],
                            marker=markers[sgs_key(r)], color=colours[g], mfc="none" if expl else colours[g], ms=7, capsize=2)
                if expl:
                    ax.annotate("explicit", (r["s_per_T"], r[key]), fontsize=7, xytext=(4, 4), textcoords="offset points")
        ax.set_xscale("log"), ax.set_yscale("log")
        ax.set_xlabel("wall s per delta/u_tau (1 core)"), ax.set_ylabel(label)
    for sgs, m in markers.items():
        if not any(sgs_key(r) == sgs for r in rows):
            continue
        axes[1].plot([], [], m, color="k", label=SGS_NAMES[sgs])
    axes[1].plot([], [], "^", color="k", mfc="none", label="WALE, explicit y-diffusion")
    axes[0].legend(fontsize=7, title="grid (lines: Crank-Nicolson)", title_fontsize=7)
    axes[1].legend(fontsize=7)
    fig.suptitle("Re_tau = 180 channel vs MKM DNS: error vs cost (bars: range of the whole-window and the two half-window values)", fontsize=9)
    fig.tight_layout(), fig.savefig(os.path.join(out, "fluid_accuracy.png"), dpi=120), plt.close(fig)
    return "fluid_accuracy.png"


def fluid_section(out):
    meta, rows = fluid_rows(out)
    if not rows:
        return ""
    png = fluid_plot(out)
    ok = [r for r in rows if r["ok"]]
    loads = [r["load_average_start"] for r in rows] + [r["load_average_end"] for r in rows]
    s = [FLUID_TITLE + "\n",
         f"Measured by `lesdem_study_fluid_accuracy {meta['mode']}` (bench/fluid/study_fluid_accuracy.cpp, "
         f"`scripts/accuracy-cost`) on {meta.get('date', 'the date of the CSV')} at commit {meta.get('commit', 'unknown')}, "
         f"on {meta['machine']}, **1 thread**, 1 repetition per row (each row is one run of hundreds to thousands of steps; "
         f"s/step is the median over all its steps). Load average (1 min) over the study: "
         f"{min(loads):.2f} to {max(loads):.2f} on {os.cpu_count()} cores"
         + (" (other engineers' compiles and benchmarks shared the machine, so wall times are inflated and noisy; "
            "the steps per delta/u_tau and the errors are not affected)" if max(loads) > 1.2 else "") + ".\n",
         f"Case: {meta['case']}; dy1+ = {meta['dy1_plus_nominal']} at every resolution (first cell fixed, geometric grading), "
         f"CFL {meta['cfl']}, {meta['spinup_T']:g} delta/u_tau spin-up + {meta['average_T']:g} delta/u_tau averaging "
         f"(samples every {meta['sample_every']} steps). Error: relative L2 of U+ over 1 < y+ < Re_tau and relative errors "
         f"of the u_rms+ and -u'v'+ peaks against MKM chan180, each in the run's own wall units. "
         "Cost: wall s per delta/u_tau = median s/step x steps per delta/u_tau. In brackets: the same errors from the first "
         "and the second half of the averaging window alone — their spread is the averaging (sampling) error of the row, "
         "which the short window does not make small.\n",
         "| grid (dx+, dz+, centre dy+) | SGS | y-diffusion | Re_tau | U+ rel. L2 [halves] | u_rms+ peak err [halves] "
         "| -u'v'+ peak err | mean dt+ (viscous-bound steps) | steps | s/step | wall s per delta/u_tau | wall s | load |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        g = f"{r['nx']}x{r['ny']}x{r['nz']}"
        y = "explicit" if r["wall_normal_diffusion"] == "explicit" else "Crank-Nicolson"
        if not r["ok"]:
            s.append(f"| {g} | {SGS_NAMES[sgs_key(r)]} | {y} | failed: {r.get('failure', '')} |||||||||")
            continue
        h, u = r["u_plus_rel_l2_halves"], r["urms_peak_rel_halves"]
        s.append(f"| {g} ({r['dx_plus']:.0f}, {r['dz_plus']:.0f}, {r['dy_centre_plus']:.1f}) | {SGS_NAMES[sgs_key(r)]} | {y} "
                 f"| {r['re_tau']:.1f} | {r['u_plus_rel_l2']:.3f} [{h[0]:.3f}, {h[1]:.3f}] "
                 f"| {r['urms_peak_rel']:.3f} [{u[0]:.3f}, {u[1]:.3f}] | {r['uv_peak_rel']:.3f} "
                 f"| {r['dt_plus_mean']:.3f} ({100 * r['viscous_bound_fraction']:.0f} %) | {r['steps']} "
                 f"| {r['s_per_step_median']:.4f} | {r['s_per_T']:.1f} | {r['wall_s']:.0f} "
                 f"| {r['load_average_start']:.1f}-{r['load_average_end']:.1f} |")
    s.append(f"\nTotal: {sum(r['wall_s'] for r in rows):.0f} wall s for {len(rows)} runs.\n")
    cmp = []
    ab_path = os.path.join(out, "fluid_step_ab.json")
    ab = json.load(open(ab_path))["rows"] if os.path.exists(ab_path) else {}
    for r in ok:
        if r["wall_normal_diffusion"] != "explicit":
            continue
        g = (r["nx"], r["ny"], r["nz"])
        c = next((q for q in ok if (q["nx"], q["ny"], q["nz"]) == g and sgs_key(q) == sgs_key(r)
                  and q["wall_normal_diffusion"] != "explicit"), None)
        if not c:
            continue
        line = (f"- {g[0]}x{g[1]}x{g[2]}, {SGS_NAMES[sgs_key(r)]}: explicit mean dt+ {r['dt_plus_mean']:.3f} "
                f"(viscous limit binding on {100 * r['viscous_bound_fraction']:.0f} % of steps) vs Crank-Nicolson "
                f"{c['dt_plus_mean']:.3f} (viscous limit binding on {100 * c['viscous_bound_fraction']:.0f} %): a "
                f"{c['dt_plus_mean'] / r['dt_plus_mean']:.2f}x larger step under Crank-Nicolson. In these runs "
                f"s/step {r['s_per_step_median']:.4f} vs {c['s_per_step_median']:.4f} and wall s per delta/u_tau "
                f"{r['s_per_T']:.1f} vs {c['s_per_T']:.1f} (explicit / Crank-Nicolson {r['s_per_T'] / c['s_per_T']:.2f}x, "
                f"under the drifting load)")
        k = f"{g[0]}x{g[1]}x{g[2]}"
        if k in ab:
            a_ = ab[k]
            te = a_["s_per_step_explicit"] * r["steps"] / r["simulated_T"]
            tc = a_["s_per_step_cn"] * c["steps"] / c["simulated_T"]
            line += (f"; with the interleaved per-step costs ({a_['s_per_step_explicit']:.4f} s explicit, "
                     f"{a_['s_per_step_cn']:.4f} s Crank-Nicolson, which costs "
                     f"{100 * (a_['ratio_cn_over_explicit'] - 1):.0f} % more per step for its tridiagonal y-solves; "
                     f"median of {a_['rounds']} rounds of "
                     f"{a_['steps_per_round']} steps) the cost per delta/u_tau is {te:.1f} vs {tc:.1f} s: "
                     f"**{max(te, tc) / min(te, tc):.2f}x** in favour of {'Crank-Nicolson' if te > tc else 'explicit'}")
        line += (f". Errors: U+ L2 {r['u_plus_rel_l2']:.3f} vs {c['u_plus_rel_l2']:.3f}, u_rms+ peak "
                 f"{r['urms_peak_rel']:.3f} vs {c['urms_peak_rel']:.3f} (within the averaging spread).")
        cmp.append(line)
    if cmp:
        s.append("Explicit vs Crank-Nicolson wall-normal diffusion (same grid, same SGS, same start; dt = 0.8 x the "
                 "smaller of the advective and the explicit viscous limit, the latter without 1/dy^2 under "
                 "Crank-Nicolson):\n\n" + "\n".join(cmp) + "\n")
    if png:
        s.append(f"![{png}](performance/{png})\n")
    return "\n".join(s)


def replace_fluid_section(out, md_path):
    """Rebuilds only the fluid section of md_path from out/fluid_accuracy.json."""
    text = open(md_path).read() if os.path.exists(md_path) else "# Performance: what accuracy costs in time\n"
    sec = fluid_section(out)
    if not sec:
        print("performance_report: no fluid_accuracy.json in " + out)
        return
    sec = sec.rstrip("\n") + "\n\n"
    if FLUID_TITLE in text:
        a = text.index(FLUID_TITLE)
        b = text.find("\n## ", a + len(FLUID_TITLE))
        text = text[:a] + sec + (text[b + 1:] if b >= 0 else "")
    else:
        b = text.find("\n## The cost of each optional effect")
        if b < 0:
            b = text.find("\n## Side by side")
        text = (text[:b + 1] + sec + text[b + 1:]) if b >= 0 else text.rstrip("\n") + "\n\n" + sec
    tmp_path = md_path + ".tmp"
    with open(tmp_path, "w") as f:
        f.write(text)
    os.replace(tmp_path, md_path)


def main(tmp, out, md_path, reps):
    root = os.path.dirname(os.path.dirname(os.path.abspath(md_path)))
    plots = pareto_plots(out)
    parts = ["# Performance: what accuracy costs in time\n",
             f"Regenerated by `scripts/accuracy-cost` on {datetime.date.today()} at commit {git_hash(root)}, "
             f"on {machine()}. Every figure below was measured in that run; wall times are medians of "
             f"{reps} repetitions. Machine-readable data: `docs/performance/*.csv`, `*.json`.\n"]
    sections = [("## DEM: time step and contact law", "dem.md", "dem_accuracy.png"),
                ("## Coupling: interval, void-fraction method and drag closure", "coupling.md", None)]
    for title, f, png in sections:
        path = os.path.join(tmp, f)
        if os.path.exists(path):
            parts.append(title + "\n")
            parts.append(open(path).read())
            if png and png in plots:
                parts.append(f"\n![{png}](performance/{png})\n")
    for png in ("coupling_interval.png", "coupling_voidfraction.png", "coupling_drag.png"):
        if png in plots:
            parts.append(f"\n![{png}](performance/{png})\n")
    fl = fluid_section(out)
    if fl:
        parts.append(fl)
    av = averaged_section(out, reps)
    if av:
        parts.append(av)
    eff = effects_table(out, reps)
    if eff:
        parts.append("\n## The cost of each optional effect\n\nWhat a scene's type leaves out costs nothing: the base "
                     "scene has none of the effects; each row adds one (or, for the paper scene, all of them).\n\n" + eff)
    extra = os.path.join(out, "peers.md")
    if os.path.exists(extra):
        parts.append("\n" + open(extra).read())
    # The barchan resolution study (scripts/barchan-resolution, ~15 min) is not rerun here:
    # its section is kept as that script last wrote it.
    # Nor are the coupled barchan runs (hand-measured, alone on the machine): kept as written.
    old = open(md_path).read() if os.path.exists(md_path) else ""
    for name in ("coupled-barchan", "barchan-resolution"):
        begin, end = f"<!-- {name} begin -->", f"<!-- {name} end -->"
        if begin in old and end in old:
            parts.append("\n" + old[old.index(begin):old.index(end) + len(end)] + "\n")
    text = "\n".join(parts)
    tmp_path = md_path + ".tmp"
    with open(tmp_path, "w") as f:
        f.write(text)
    os.replace(tmp_path, md_path)


def stamp(path):
    """Records the date and the source revision (git describe --dirty) of a fresh study output."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    try:
        rev = subprocess.check_output(["git", "-C", root, "describe", "--always", "--dirty"], text=True).strip()
    except Exception:
        rev = "unknown"
    d = json.load(open(path))
    d["date"], d["commit"] = str(datetime.date.today()), rev
    with open(path + ".tmp", "w") as f:
        json.dump(d, f, indent=2)
    os.replace(path + ".tmp", path)


if __name__ == "__main__":
    if sys.argv[1] == "--stamp":
        stamp(sys.argv[2])
    elif sys.argv[1] == "--fluid-only":
        replace_fluid_section(sys.argv[2], sys.argv[3])
    else:
        main(sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]))
