#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Plot helpers shared by the lesdem examples: bed height maps (top views with the dune
outline), time series and PDFs / histograms from CSV, and a reader for lesdem's .vti files.

Pure matplotlib + numpy (Debian's python3-matplotlib under /usr/bin/python3). When
matplotlib is missing every plot function prints one line saying so and returns False, so
an example never fails for want of plots.

Library use (from an example's plot script):
    import sys; sys.path.insert(0, "<repo>/scripts"); import plot_lib as pl
    pl.plot_height_maps(["bed_0001.vti", "bed_0100.vti"], "top_views.png",
                        titles=["t = 0", "t = 2 t_c"], threshold=1e-3, length_scale=1.25e-3)
    pl.plot_time_series("dune.csv", "t", ["L", "W", "Lh"], "lengths.png",
                        x_scale=1 / t_c, y_scale=1 / L_drag, xlabel="t / t_c", ylabel="/ L_drag")
    pl.plot_curves("horn_pdf.csv", "r", ["pdf"], "radius_pdf.png")
    pl.plot_histogram("angles.csv", "phi", "frequency", "angles.png", polar=True)
Command line:  plot_lib.py heightmap FILE.vti OUT.png [--threshold H]
               plot_lib.py series FILE.csv XCOL YCOL[,YCOL...] OUT.png
               plot_lib.py selftest DIR [EXPORTED_DIR]
"""
import csv
import json
import os
import re
import sys

try:
    import numpy as np
except ImportError:  # numpy comes with matplotlib; without it nothing here can work
    np = None

_MPL = None


def have_matplotlib(what="plots"):
    """True if matplotlib (Agg backend) is importable; otherwise prints a skip message."""
    global _MPL
    if _MPL is None:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt  # noqa: F401
            _MPL = plt
        except Exception:  # ImportError, or a broken installation
            _MPL = False
    if _MPL is False or np is None:
        print(f"plot_lib: matplotlib/numpy not available to {sys.executable}; skipping {what} "
              "(apt-get install python3-matplotlib)")
        return False
    return True


def start_plot_script(argv, usage, what):
    """The common start of an example's plot script, called as SCRIPT OUT_DIR [SCRIPTS_DIR]:
    returns (OUT_DIR, matplotlib.pyplot). Prints `usage` and exits 2 without OUT_DIR; exits 0
    with have_matplotlib's skip message when matplotlib is missing (plots never fail a run)."""
    if len(argv) < 2:
        print(usage)
        sys.exit(2)
    if not have_matplotlib(what):
        sys.exit(0)
    return argv[1], _MPL


def read_csv(path):
    """Reads a CSV with a header line into {column: numpy array} (numbers; NaN if not)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header = [h.strip() for h in rows[0]]
    cols = {h: [] for h in header}
    for r in rows[1:]:
        for h, v in zip(header, r):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(float("nan"))
    return {h: np.asarray(v, dtype=float) for h, v in cols.items()}


_VTK_TYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "UInt64": "<u8",
              "Int32": "<i4", "UInt8": "u1"}


def read_vtk_appended(path):
    """Reads a lesdem VTK XML file (raw appended data, UInt64 headers).

    Returns (attributes of the data-set element, {array name: numpy array with shape
    (tuples,) or (tuples, components)})."""
    with open(path, "rb") as f:
        data = f.read()
    marker = data.find(b'<AppendedData encoding="raw">')
    if marker < 0:
        raise ValueError(f"{path}: no raw AppendedData section (not written by lesdem?)")
    head = data[:marker].decode("utf-8")
    if 'header_type="UInt64"' not in head:
        raise ValueError(f"{path}: expected header_type=UInt64")
    base = data.index(b"_", marker) + 1
    m = re.search(r'<(ImageData|RectilinearGrid|PolyData)([^>]*)>', head)
    attrs = dict(re.findall(r'(\w+)="([^"]*)"', m.group(2))) if m else {}
    arrays = {}
    for t, name, comps, off in re.findall(
            r'<DataArray type="(\w+)" Name="([^"]*)" NumberOfComponents="(\d+)" '
            r'format="appended" offset="(\d+)"/>', head):
        at = base + int(off)
        nbytes = int.from_bytes(data[at:at + 8], "little")
        a = np.frombuffer(data[at + 8:at + 8 + nbytes], dtype=_VTK_TYPES[t])
        c = int(comps)
        arrays[name] = a.reshape(-1, c) if c > 1 else a
    return attrs, arrays


def read_height_map(path, name="h"):
    """Reads a bed height map .vti (points {nx, 1, nz}) -> (x, z, h[nz, nx]) in metres."""
    attrs, arrays = read_vtk_appended(path)
    ext = [int(v) for v in attrs["WholeExtent"].split()]
    ox, _, oz = (float(v) for v in attrs["Origin"].split())
    sx, _, sz = (float(v) for v in attrs["Spacing"].split())
    nx, nz = ext[1] - ext[0] + 1, ext[5] - ext[4] + 1
    h = arrays[name].reshape(nz, nx)
    return ox + sx * np.arange(nx), oz + sz * np.arange(nz), h


def _draw_height_map(ax, x, z, h, threshold, length_scale, title, vmax=None):
    s = 1.0 / length_scale
    im = ax.pcolormesh(x * s, z * s, h * s, shading="nearest", cmap="copper", vmin=0.0,
                       vmax=None if vmax is None else vmax * s)
    if threshold is not None and np.nanmax(h) > threshold:
        ax.contour(x * s, z * s, h, levels=[threshold], colors="cyan", linewidths=1.0)
    ax.set_aspect("equal")
    if title:
        ax.set_title(title, fontsize=9)
    return im


def _length_label(length_scale):
    return "m" if length_scale == 1.0 else ("mm" if length_scale == 1e-3 else "L_drag")


def plot_height_map(source, out_png, threshold=None, length_scale=1.0, title=None):
    """Top view of h(x, z) (flow left to right) with the outline h = threshold.

    source: a .vti path or a tuple (x, z, h[nz, nx]); length_scale divides every length
    (1e-3 for mm, L_drag for the paper's normalisation)."""
    return plot_height_maps([source], out_png, threshold=threshold, length_scale=length_scale,
                            titles=[title] if title else None)


def plot_height_maps(sources, out_png, threshold=None, length_scale=1.0, titles=None, columns=None):
    """Several top views side by side (the paper's Fig. 3), one colour scale."""
    if not have_matplotlib(os.path.basename(out_png)):
        return False
    plt = _MPL
    maps = [read_height_map(s) if isinstance(s, str) else s for s in sources]
    vmax = max(float(np.nanmax(m[2])) for m in maps) or None
    n = len(maps)
    cols = columns or min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols + 1.0, 3.2 * rows), squeeze=False,
                             constrained_layout=True)
    im = None
    for q, (x, z, h) in enumerate(maps):
        ax = axes[q // cols][q % cols]
        im = _draw_height_map(ax, x, z, h, threshold, length_scale,
                              titles[q] if titles and q < len(titles) else None, vmax)
        ax.set_xlabel(f"x [{_length_label(length_scale)}]")
        ax.set_ylabel(f"z [{_length_label(length_scale)}]")
    for q in range(n, rows * cols):
        axes[q // cols][q % cols].axis("off")
    fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.8, label=f"h [{_length_label(length_scale)}]")
    fig.savefig(out_png, dpi=130)
    plt.close(fig)
    return True


def plot_time_series(csv_path, x_col, y_cols, out_png, x_scale=1.0, y_scale=1.0, xlabel=None,
                     ylabel=None, labels=None, title=None, markers=True, reference=None):
    """Columns y_cols against x_col of a CSV, scaled (e.g. t / t_c, L / L_drag).

    reference: optional list of (label, x array, y array) drawn as filled symbols
    (experimental or paper values)."""
    if not have_matplotlib(os.path.basename(out_png)):
        return False
    plt = _MPL
    d = read_csv(csv_path)
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for q, c in enumerate(y_cols):
        if c not in d:
            raise KeyError(f"{csv_path}: no column {c!r} (have {', '.join(d)})")
        ax.plot(d[x_col] * x_scale, d[c] * y_scale, "o-" if markers else "-", mfc="none", ms=4,
                label=labels[q] if labels else c)
    for (lab, rx, ry) in reference or []:
        ax.plot(np.asarray(rx), np.asarray(ry), "s", label=lab)
    ax.set_xlabel(xlabel or x_col)
    ax.set_ylabel(ylabel or ", ".join(y_cols))
    if title:
        ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)
    return True


def plot_curves(csv_path, x_col, y_cols, out_png, xlabel=None, ylabel="PDF", labels=None, title=None):
    """PDFs (or any curves) sharing an abscissa column, as lines."""
    return plot_time_series(csv_path, x_col, y_cols, out_png, xlabel=xlabel, ylabel=ylabel,
                            labels=labels, title=title, markers=False)


def plot_histogram(csv_path, centre_col, value_col, out_png, polar=False, xlabel=None,
                   ylabel="frequency", title=None):
    """Bars of value_col at centre_col; polar=True draws angles in degrees on a polar axis
    with 0 deg along +z, counter-clockwise (the paper's convention: flow at 270 deg)."""
    if not have_matplotlib(os.path.basename(out_png)):
        return False
    plt = _MPL
    d = read_csv(csv_path)
    c, v = d[centre_col], d[value_col]
    width = float(np.median(np.diff(c))) if len(c) > 1 else 1.0
    if polar:
        fig = plt.figure(figsize=(4.5, 4.5))
        ax = fig.add_subplot(projection="polar")
        ax.bar(np.radians(c), v, width=np.radians(width), edgecolor="k", alpha=0.7)
        ax.set_theta_zero_location("E")
        ax.set_theta_direction(1)
    else:
        fig, ax = plt.subplots(figsize=(5.5, 3.8))
        ax.bar(c, v, width=width, edgecolor="k", alpha=0.7)
        ax.set_xlabel(xlabel or centre_col)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)
    return True


def plot_trajectories(csv_path, out_png, ids=None, centre=(0.0, 0.0), radius=1.0, title=None):
    """Pathlines from a long-format CSV (id, t, x, y, z): z / R across, x / R downwards
    (flow from top to bottom, as the paper's Fig. 9), with the initial pile circle."""
    if not have_matplotlib(os.path.basename(out_png)):
        return False
    plt = _MPL
    d = read_csv(csv_path)
    fig, ax = plt.subplots(figsize=(4.8, 5.2))
    for gid in (ids if ids is not None else np.unique(d["id"])):
        sel = d["id"] == gid
        ax.plot((d["z"][sel] - centre[1]) / radius, (d["x"][sel] - centre[0]) / radius, lw=0.8)
    th = np.linspace(0, 2 * np.pi, 200)
    ax.plot(np.cos(th), np.sin(th), "k--", lw=1)
    ax.invert_yaxis()
    ax.set_aspect("equal")
    ax.set_xlabel("z / R")
    ax.set_ylabel("x / R  (flow downwards)")
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)
    return True


def plot_celerity_references(ax):
    """The two reference points of every celerity-against-Shields figure: this model's
    paper-size pile run to 11.2 s on the coarse grid (docs/barchan-experiments.md) and the
    paper's case 1, whose C ~ 5.6 mm/s is implied by L ~ 45 mm over t_c ~ 8.1 s."""
    ax.plot([0.040], [1.43], "kD", ms=7, label="this model, paper-size pile (coarse grid, one run)")
    ax.plot([0.040], [5.6], "r*", ms=14, label="the paper's case 1 (implied, 40,000 grains)")


def _selftest(out_dir, exported=None):
    """Plots synthetic data (and, if given, the files exported by the C++ test) and checks
    the .vti reader against the values the C++ side recorded in expected.json."""
    os.makedirs(out_dir, exist_ok=True)
    if np is None:
        print("plot_lib: numpy not available; skipping the selftest")
        return 0
    if exported:
        with open(os.path.join(exported, "expected.json")) as f:
            exp = json.load(f)
        x, z, h = read_height_map(os.path.join(exported, "crescent.vti"))
        assert h.shape == (exp["nz"], exp["nx"]), (h.shape, exp)
        # expected.json holds 10 significant digits
        close = lambda a, b: abs(a - b) <= 1e-9 * max(abs(a), abs(b), 1e-30)
        assert close(float(h.max()), exp["h_max"]), (h.max(), exp)
        assert close(x[0], exp["x_first"]) and close(z[0], exp["z_first"]), (x[0], z[0], exp)
        k, i = exp["probe_k"], exp["probe_i"]
        assert exp["probe_h"] > 0 and close(float(h[k, i]), exp["probe_h"]), (h[k, i], exp["probe_h"])
        _, arr = read_vtk_appended(os.path.join(exported, "grains.vtp"))
        assert arr["Points"].shape == (exp["grains"], 3)
        print("plot_lib: exported .vti/.vtp read back exactly")
    if not have_matplotlib("selftest plots"):
        return 0
    zz, xx = np.meshgrid(np.linspace(-0.03, 0.03, 61), np.linspace(-0.03, 0.05, 81), indexing="ij")
    hh = np.maximum(0.0, 0.004 * np.minimum(1 - (xx ** 2 + zz ** 2) / 0.02 ** 2,
                                            ((xx - 0.012) ** 2 + zz ** 2) / 0.016 ** 2 - 1))
    sources = [(xx[0], zz[:, 0], hh)]
    if exported:
        sources.append(os.path.join(exported, "crescent.vti"))
    ok = plot_height_maps(sources, os.path.join(out_dir, "top_views.png"), threshold=2e-4,
                          length_scale=1e-3, titles=["synthetic", "exported"])
    series = os.path.join(out_dir, "series.csv")
    with open(series, "w") as f:
        f.write("t,L,W,Lh\n")
        for q in range(20):
            f.write(f"{q},{30 + q * 0.1},{40 - q * 0.05},{min(q, 10) * 1.5}\n")
    ok &= plot_time_series(series, "t", ["L", "W", "Lh"], os.path.join(out_dir, "series.png"),
                           x_scale=0.1, xlabel="t / t_c", ylabel="length / L_drag")
    pdf = os.path.join(out_dir, "pdf.csv")
    with open(pdf, "w") as f:
        f.write("r,pdf,phi,frequency\n")
        for q in range(36):
            r = q / 12.0
            f.write(f"{r},{np.exp(-(r - 1.2) ** 2 / 0.1)},{5 + 10 * q},{abs(np.sin(np.radians(5 + 10 * q)))}\n")
    ok &= plot_curves(pdf, "r", ["pdf"], os.path.join(out_dir, "pdf.png"), xlabel="|r1 - rc| / R")
    ok &= plot_histogram(pdf, "phi", "frequency", os.path.join(out_dir, "angles.png"), polar=True)
    for name in ("top_views.png", "series.png", "pdf.png", "angles.png"):
        p = os.path.join(out_dir, name)
        assert os.path.getsize(p) > 1000, p
    print(f"plot_lib: selftest plots written to {out_dir}")
    return 0 if ok else 1


def main(argv):
    if len(argv) >= 3 and argv[1] == "heightmap":
        thr = float(argv[argv.index("--threshold") + 1]) if "--threshold" in argv else None
        return 0 if plot_height_map(argv[2], argv[3], threshold=thr, length_scale=1e-3) else 0
    if len(argv) >= 6 and argv[1] == "series":
        plot_time_series(argv[2], argv[3], argv[4].split(","), argv[5])
        return 0
    if len(argv) >= 3 and argv[1] == "selftest":
        return _selftest(argv[2], argv[3] if len(argv) > 3 else None)
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
