#!/usr/bin/env python3
"""Census of the grains on the floor in lesdem-barchan's VTK snapshots (grains_N.vtp): how
many sit on the floor (centre within `--floor` of y = 0), grouped by their number of floor
neighbours (centres closer than `--contact` in x-z), with the median speed and mean u_x of
each group, and the footprint volume (h > 1.5 d) of the matching bed_N.vti. Dense floor
patches that barely move are the jammed monolayer of docs/barchan-experiments.md (developed flow).
Usage: barchan_floor_grains.py [--floor 3e-4] [--contact 5.5e-4] RUN_DIR [N ...]
(N: snapshot numbers; default all). Needs numpy (Debian: /usr/bin/python3, python3-numpy)."""
import argparse, glob, os, re, struct, sys

try:
    import numpy as np
except ImportError:
    sys.exit("barchan_floor_grains.py: numpy missing (apt-get install -y python3-numpy; run with /usr/bin/python3)")

GROUPS = [(0, 0), (1, 2), (3, 4), (5, 1 << 30)]


def appended_arrays(path):
    """The raw appended arrays of a lesdem VTK XML file (UInt64 headers), by name."""
    b = open(path, "rb").read()
    start = b.index(b"_", b.index(b"<AppendedData")) + 1
    head = b[:start].decode("latin1")
    out = {}
    for m in re.finditer(r'type="(\w+)" Name="(\w+)" NumberOfComponents="(\d+)" format="appended" offset="(\d+)"', head):
        kind, name, nc, off = m.group(1), m.group(2), int(m.group(3)), int(m.group(4))
        n = struct.unpack("<Q", b[start + off:start + off + 8])[0]
        a = np.frombuffer(b[start + off + 8:start + off + 8 + n], dtype="<u8" if kind == "UInt64" else "<f8")
        out[name] = a.reshape(-1, nc) if nc > 1 else a
    return out, head


def footprint_volume(path, threshold):
    arrays, head = appended_arrays(path)
    sx, _, sz = (float(v) for v in re.search(r'Spacing="([^"]+)"', head).group(1).split())
    h = arrays["h"]
    return float(h[h > threshold].sum() * sx * sz)


def census(run, n, floor, contact, threshold):
    g, _ = appended_arrays(os.path.join(run, f"grains_{n}.vtp"))
    x, v = g["Points"], g["velocity"]
    on = x[:, 1] < floor
    xf, vf = x[on][:, [0, 2]], v[on]
    # Neighbour counts in row blocks: the paper cases have ~10^4 floor grains (a full N x N
    # distance matrix would need gigabytes).
    neighbours = np.empty(len(xf), dtype=int)
    for i in range(0, len(xf), 2048):
        d2 = ((xf[i:i + 2048, None, :] - xf[None, :, :]) ** 2).sum(-1)
        neighbours[i:i + 2048] = (d2 < contact * contact).sum(1) - 1
    speed = np.linalg.norm(vf, axis=1)
    groups = []
    for lo, hi in GROUPS:
        m = (neighbours >= lo) & (neighbours <= hi)
        nan = float("nan")
        groups.append((int(m.sum()), float(np.median(speed[m])) * 1e3 if m.any() else nan,
                       float(vf[m, 0].mean()) * 1e3 if m.any() else nan))
    bed = os.path.join(run, f"bed_{n}.vti")
    volume = footprint_volume(bed, threshold) if os.path.exists(bed) else float("nan")
    return {"grains": len(x), "on_floor": int(on.sum()), "groups": groups, "footprint_volume_m3": volume}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--floor", type=float, default=3e-4, help="floor grain: centre y below this, m")
    ap.add_argument("--contact", type=float, default=5.5e-4, help="floor neighbours: x-z centre distance below this, m")
    ap.add_argument("--threshold", type=float, default=7.5e-4, help="footprint: h above this, m (1.5 d)")
    ap.add_argument("run")
    ap.add_argument("snapshots", nargs="*", type=int)
    a = ap.parse_args()
    ns = a.snapshots or sorted(int(re.search(r"grains_(\d+)\.vtp", p).group(1)) for p in glob.glob(os.path.join(a.run, "grains_*.vtp")))
    print("snapshot | grains | on floor | " + " | ".join(f"{lo}-{hi if hi < 1 << 30 else ''} nbrs: n, median |v| mm/s, mean u_x mm/s" for lo, hi in GROUPS)
          + " | footprint volume m3")
    for n in ns:
        r = census(a.run, n, a.floor, a.contact, a.threshold)
        print(f"{n} | {r['grains']} | {r['on_floor']} | " + " | ".join(f"{c[0]}, {c[1]:.2g}, {c[2]:.2g}" for c in r["groups"])
              + f" | {r['footprint_volume_m3']:.3g}")


if __name__ == "__main__":
    main()
