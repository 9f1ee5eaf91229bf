#!/usr/bin/env python3
"""Summarises scripts/barchan-resolution: L, W, L_h / L_drag of the dune at common times for
the reduced preset's grid and a coarser one, their differences, and the cost of each run.
Usage: barchan_resolution_report.py WORK OUT_DIR PERFORMANCE_MD"""
import csv, json, os, sys, datetime, subprocess

L_DRAG = 2500.0 / 1000.0 * 0.5e-3  # (rho_p / rho_f) d, m
RUNS = [("base", "56 x 48 x 48"), ("coarse", "42 x 36 x 36")]
BEGIN, END = "<!-- barchan-resolution begin -->", "<!-- barchan-resolution end -->"


def load(work, name):
    rows = list(csv.DictReader(open(os.path.join(work, name, "dune.csv"))))
    rows = [r for r in rows if r["found"] == "1"]
    summ = json.load(open(os.path.join(work, name, "summary.json")))
    return rows, summ


def at(rows, t):
    best = min(rows, key=lambda r: abs(float(r["t"]) - t))
    return {k: float(best[k]) / L_DRAG for k in ("L", "W", "Lh")} | {"t": float(best["t"]), "horns": int(best["horns"])}


def main():
    work, out, md = sys.argv[1:4]
    data = {n: load(work, n) for n, _ in RUNS}
    t_last = min(float(data[n][0][-1]["t"]) for n, _ in RUNS)
    times = [round(t_last * f / 4.0, 3) for f in (1, 2, 3, 4)]
    table, js = [], {"machine": "2-core AMD EPYC VM, 1 thread per run, both runs at once",
                     "date": datetime.date.today().isoformat(), "runs": {}, "times": times}
    try:
        js["commit"] = subprocess.check_output(["git", "rev-parse", "--short", "HEAD"], text=True).strip()
    except Exception:
        pass
    for n, grid in RUNS:
        rows, s = data[n]
        js["runs"][n] = {"grid": grid, "seconds_per_simulated_second": s.get("seconds_per_simulated_second"),
                         "wall_seconds": s.get("wall_seconds"), "t_horns_over_tc": s.get("t_horns_over_tc"),
                         "t_c": s.get("t_c"), "phase_seconds": s.get("phase_seconds_this_session", {}),
                         "at": {str(t): at(rows, t) for t in times}}
    with open(os.path.join(out, "barchan_resolution.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s", "grid", "L_over_Ldrag", "W_over_Ldrag", "Lh_over_Ldrag", "horns"])
        for t in times:
            for n, grid in RUNS:
                a = js["runs"][n]["at"][str(t)]
                w.writerow([t, grid, f"{a['L']:.3f}", f"{a['W']:.3f}", f"{a['Lh']:.3f}", a["horns"]])
    json.dump(js, open(os.path.join(out, "barchan_resolution.json"), "w"), indent=1)
    b, c = js["runs"]["base"], js["runs"]["coarse"]
    lines = [BEGIN, "## Barchan: grid resolution of the `reduced` preset", "",
             f"`scripts/barchan-resolution` ({js['date']}, {js['machine']}; one repetition each, "
             f"commit {js.get('commit', '?')}): the `reduced` preset (5,000 grains, R = 12.5 mm, case 1 Shields) "
             f"at its grid and a coarser one with the same first cell, {t_last:.2f} s of coupled flow. "
             "Reference: the finer grid (no converged barchan exists in this preset: see docs/validation-barchan.md).", "",
             "| t (s) | L / L_drag fine, coarse | W / L_drag fine, coarse | L_h / L_drag fine, coarse | relative change L, W |",
             "|---|---|---|---|---|"]
    for t in times:
        a, k = b["at"][str(t)], c["at"][str(t)]
        lines.append(f"| {t:.2f} | {a['L']:.2f}, {k['L']:.2f} | {a['W']:.2f}, {k['W']:.2f} | {a['Lh']:.2f}, {k['Lh']:.2f} | "
                     f"{(k['L'] - a['L']) / a['L']:+.1%}, {(k['W'] - a['W']) / a['W']:+.1%} |")
    cb, cc = b["seconds_per_simulated_second"], c["seconds_per_simulated_second"]
    fmt = lambda v: "never" if v is None else f"{v:.2f}"

    def share(r):
        ph = r["phase_seconds"]
        tot = sum(ph.get(k, 0.0) for k in ("dem_s", "fluid_s", "coupling_s"))
        if not tot:
            return "phase times not recorded"
        return ", ".join(f"{k[:-2]} {ph.get(k, 0.0) / tot:.0%}" for k in ("dem_s", "fluid_s", "coupling_s"))
    dl = [abs(c["at"][str(t)]["L"] - b["at"][str(t)]["L"]) / b["at"][str(t)]["L"] for t in times]
    # The frame-to-frame spread of the fine run itself: how much L moves between these times.
    fl = [b["at"][str(t)]["L"] for t in times]
    spread = (max(fl) - min(fl)) / (sum(fl) / len(fl))
    lines += ["", f"Cost (coupled phase, wall seconds per simulated second): fine {cb:.0f}, coarse {cc:.0f} "
              f"(fine / coarse = {cb / cc:.2f}); horns first detected at t/t_c = {fmt(b['t_horns_over_tc'])} (fine), "
              f"{fmt(c['t_horns_over_tc'])} (coarse).", "",
              f"Reading: the mean |change| of L between the grids is {sum(dl) / len(dl):.0%}, against a "
              f"{spread:.0%} spread of L over these times within the fine run alone: one realisation per grid "
              "cannot separate the grid's effect from the turbulence's; an ensemble (several seeds per grid) "
              "would. The cost barely depends on the fluid grid because the DEM sub-steps (dt = 5e-6 s, "
              f"5,000 grains) dominate the coupled step: {share(b)} (fine) and {share(c)} (coarse). Data: `docs/performance/barchan_resolution.{{csv,json}}`.", END]
    text = open(md).read() if os.path.exists(md) else ""
    block = "\n".join(lines) + "\n"
    if BEGIN in text and END in text:
        text = text[:text.index(BEGIN)] + block + text[text.index(END) + len(END) + 1:]
    else:  # appended, where performance_report.py keeps it
        text = text.rstrip("\n") + "\n\n" + block
    tmp = md + ".tmp"
    open(tmp, "w").write(text)
    os.replace(tmp, md)


if __name__ == "__main__":
    main()
