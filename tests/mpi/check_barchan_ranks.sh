#!/usr/bin/env bash
# lesdem-barchan under mpirun, every phase (spin-up, pour, hold, coupled run, analysis, fixed
# bed, VTK of the grains and the flow):
# - a short smoke run (a 2 ms pour, 6 ms coupled) at 1 rank (the serial path) and at 2 and 4
#   ranks gives the same summary to 1e-9 relative (every number but wall times; measured: equal
#   to the 10 digits written) and the same files, with per-rank spin-up and state files and
#   each flow frame as a .pvtr of per-rank pieces;
# - the whole smoke preset at 2 ranks completes; its pile (after a 30 ms pour, 6,000 DEM steps of
#   falling grains) matches the serial one to 1e-3 relative (measured 1.4e-5 in height: a
#   granular pour amplifies the summation-order differences of the first steps, as it does a
#   change of Young's modulus by 1e-15 in a serial run, 6e-6; the later dune differs as two
#   realisations of it do);
# - a 2-rank run stopped at 3 ms and resumed from its per-rank states equals the straight run
#   (dune, flux, fixed-bed profiles, final bed map byte for byte);
# - a resume at another rank count is refused naming the missing file; the options a split run
#   does not have (sleeping grains, other force sets) are refused by name.
#   check_barchan_ranks.sh LESDEM_BARCHAN MPIEXEC [MPIEXEC_PREFLAGS...]
set -euo pipefail
exe="$1"; mpiexec="$2"; shift 2
pre=("$@")
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
run() { local np="$1"; shift; OMP_NUM_THREADS=1 "$mpiexec" "${pre[@]}" -np "$np" "$exe" --preset smoke --threads 1 --quiet --set spinup_from= "$@"; }
short=(--set t_pour=0.002 --set frame_dt=0.002 --set flux_interval=0.002 --set vtk_dt=0.003 --set vtk_fluid_dt=0.003 --set fixed_bed=0.002)
for np in 1 2 4; do run "$np" "${short[@]}" --set t_end=0.006 --out "$work/np$np"; done
ls "$work/np2"/state.rank0of2.bin "$work/np2"/state.rank1of2.bin "$work/np4"/spinup.rank3of4.bin > /dev/null
python3 - "$work" <<'PY'
import json, os, re, sys
w = sys.argv[1]
def flat(d, p=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict): out.update(flat(v, p + k + "."))
        else: out[p + k] = v
    return out
s = {n: flat(json.load(open(f"{w}/np{n}/summary.json"))) for n in (1, 2, 4)}
assert [s[n]["ranks"] for n in (1, 2, 4)] == [1, 2, 4], [s[n]["ranks"] for n in s]
assert s[1]["completed"] and s[1]["grains_initial"] == 300, s[1]
timing = re.compile(r"wall|seconds|ranks")
compared = 0
for n in (2, 4):
    for key, b in s[1].items():
        if timing.search(key): continue
        a = s[n][key]
        if isinstance(b, float) and isinstance(a, float):
            assert abs(a - b) <= 1e-9 * max(abs(b), 1e-300), (n, key, a, b)
        else:
            assert a == b, (n, key, a, b)
        compared += 1
# The same outputs, the one-rank files (spinup.bin, state.bin, fluid.bin) as per-rank ones and
# each flow frame fluid_<f>.vtr as fluid_<f>.pvtr with one piece fluid_<f>_<r>.vtr per rank.
files = {n: set(os.listdir(f"{w}/np{n}")) for n in (1, 2, 4)}
piece = re.compile(r"fluid_\d+_\d+\.vtr")
for n in (2, 4):
    split = {f for f in files[n] if ".rank" not in f}
    frames = {f for f in split if f.endswith(".pvtr")}
    pieces = {f for f in split if piece.fullmatch(f)}
    assert frames and pieces == {f"{f[:-5]}_{r}.vtr" for f in frames for r in range(n)}, (n, sorted(frames), sorted(pieces))
    assert all(f in open(f"{w}/np{n}/fluid.pvd").read() for f in frames), (n, frames)
    split = (split - frames - pieces) | {f[:-5] + ".vtr" for f in frames}
    assert split == files[1] - {"spinup.bin", "spinup.bin.wall", "state.bin", "fluid.bin"}, (n, split ^ files[1])
print(f"2 and 4 ranks: {compared // 2} summary values equal the serial run's; L/L_drag {s[2]['L_final_over_Ldrag']}, "
      f"plane crossings {s[2]['grains_crossing_planes']}, {len(files[2])} files")
PY
# The whole preset at 2 ranks, against the serial pile.
run 1 --out "$work/full1"
run 2 --out "$work/full2"
python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
a, b = (json.load(open(f"{w}/{d}/summary.json")) for d in ("full1", "full2"))
assert b["completed"] and b["ranks"] == 2 and b["grains_initial"] == a["grains_initial"], b
for key in ("pile_height_mm", "pile_L_mm", "pile_W_mm"):
    rel = abs(b[key] - a[key]) / abs(a[key])
    print(f"smoke at 2 ranks: {key} {b[key]} against {a[key]} serial (relative {rel:.1e})")
    assert rel < 1e-3, (key, a[key], b[key])
PY
# Stopped at 3 ms, resumed to 6 ms at 2 ranks: the straight 2-rank run's results.
run 2 "${short[@]}" --set t_end=0.003 --out "$work/stopped"
run 2 "${short[@]}" --set t_end=0.006 --resume "$work/stopped" --out "$work/resumed"
for f in dune.csv flux.csv fixed_bed_profiles.csv bed_final.vti; do
  cmp "$work/np2/$f" "$work/resumed/$f" || { echo "resumed $f differs from the straight run's"; exit 1; }
done
echo "2 ranks: the resumed run equals the straight one (dune.csv, flux.csv, fixed_bed_profiles.csv, bed_final.vti)"
# Another rank count finds no state of its own; what a split run lacks is refused by name.
refused() {
  local name="$1" want="$2"; shift 2
  if run "$@" --out "$work/$name" 2> "$work/$name.err"; then echo "$name: accepted"; exit 1; fi
  grep -q "$want" "$work/$name.err" || { echo "$name: the refusal does not say '$want':"; cat "$work/$name.err"; exit 1; }
}
refused wrong_count "state.rank0of4.bin" 4 "${short[@]}" --set t_end=0.006 --resume "$work/np2"
refused sleep "sleep under mpirun (2 ranks)" 2 --set sleep=1
refused lift "forces / equations under mpirun" 2 --set forces=paper+lift
echo "check_barchan_ranks: passed"
