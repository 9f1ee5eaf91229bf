#!/usr/bin/env bash
# lesdem-channel under mpirun: the smoke case at 1 rank (the serial path) and at 2 and 4 ranks
# (z-slabs) gives the same summary to 1e-9 relative (u_tau, tau_w, u_bulk, re_tau, the steps
# equal); a run stopped after 6 steps and resumed from its per-rank checkpoints equals, value
# for value, the one run straight through; a VTK snapshot at 2 ranks is a .pvtr of one piece per rank;
# a resume at another rank count is refused naming the missing file.
#   check_channel_ranks.sh LESDEM_CHANNEL MPIEXEC [MPIEXEC_PREFLAGS...]
set -euo pipefail
exe="$1"; mpiexec="$2"; shift 2
pre=("$@")
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
run() { local np="$1"; shift; OMP_NUM_THREADS=1 "$mpiexec" "${pre[@]}" -np "$np" "$exe" --preset smoke --set vtk_snapshots=0 --threads 1 --quiet "$@"; }
run 1 --out "$work/np1"
for np in 2 4; do run "$np" --out "$work/np$np"; done
ls "$work/np2"/checkpoint.rank0of2.bin "$work/np2"/checkpoint.rank1of2.bin > /dev/null
python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
s = {n: json.load(open(f"{w}/np{n}/summary.json")) for n in (1, 2, 4)}
assert s[1]["ranks"] == 1 and s[2]["ranks"] == 2 and s[4]["ranks"] == 4, [s[n]["ranks"] for n in s]
for n in (2, 4):
    assert s[n]["steps"] == s[1]["steps"], ("steps", n, s[n]["steps"], s[1]["steps"])
    for key in ("u_tau", "tau_w", "u_bulk", "re_tau", "simulated_time"):
        a, b = s[n][key], s[1][key]
        rel = abs(a - b) / max(abs(b), 1e-300)
        print(f"{n} ranks: {key} {a:.15g} against {b:.15g} at 1 rank (relative {rel:.2e})")
        assert rel < 1e-9, (key, n, a, b)
PY
# Stopped at 2 ranks after 6 steps, resumed to the end: the same as the straight 2-rank run.
run 2 --set max_steps=6 --out "$work/stopped"
run 2 --resume "$work/stopped" --out "$work/resumed"
python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
a, b = (json.load(open(f"{w}/{d}/summary.json")) for d in ("np2", "resumed"))
for key in ("steps", "u_tau", "tau_w", "u_bulk", "re_tau", "simulated_time"):
    assert a[key] == b[key], (key, a[key], b[key])
print("2 ranks: resumed run equals the straight one:", {k: a[k] for k in ("steps", "u_tau")})
PY
# VTK snapshots at 2 ranks: a .pvtr listing each rank's piece, each piece of half the planes
# (the flow's arrays of a piece take half the one-rank file's bytes, its header and x, y a
# whole copy: together the pieces exceed the one-rank file by less than one header each).
run 1 --set vtk_snapshots=1 --out "$work/vtk1"
run 2 --set vtk_snapshots=1 --out "$work/vtk2"
grep -q channel_0.pvtr "$work/vtk2/channel.pvd"
grep -q 'Source="channel_0_0.vtr"' "$work/vtk2/channel_0.pvtr"
grep -q 'Source="channel_0_1.vtr"' "$work/vtk2/channel_0.pvtr"
one=$(stat -c %s "$work/vtk1/channel_0.vtr")
pieces=$(( $(stat -c %s "$work/vtk2/channel_0_0.vtr") + $(stat -c %s "$work/vtk2/channel_0_1.vtr") ))
[ "$pieces" -gt "$one" ] && [ "$pieces" -lt $(( one + 4096 )) ] || { echo "the 2-rank pieces ($pieces bytes) do not split the 1-rank snapshot ($one bytes)"; exit 1; }
# Another rank count finds no checkpoint of its own.
if run 4 --resume "$work/np2" --out "$work/wrong" 2> "$work/wrong.err"; then
  echo "a 4-rank resume of a 2-rank run was accepted"; exit 1
fi
grep -q "checkpoint.rank0of4.bin" "$work/wrong.err" || { echo "the refusal does not name the file:"; cat "$work/wrong.err"; exit 1; }
echo "check_channel_ranks: passed"
