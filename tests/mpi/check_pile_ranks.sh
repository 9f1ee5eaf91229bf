#!/usr/bin/env bash
# lesdem-pile --preset bench under mpirun: LIGGGHTS' settled-bed benchmark at 1,000 grains on
# 1 rank (the serial path) and on 2 and 4 ranks (z slabs). Every rank's grains are counted
# once (1,000), the summary says the ranks, and the settled bed is the same bed: its top
# within 0.25 mm and its solid fraction between 1 and 3 mm within 0.03 of the 1-rank run's
# (the pour is chaotic: the positions differ by round-off amplified, the packing does not).
# Another preset under mpirun is refused by name.
#   check_pile_ranks.sh LESDEM_PILE MPIEXEC [MPIEXEC_PREFLAGS...]
set -euo pipefail
exe="$1"; mpiexec="$2"; shift 2
pre=("$@")
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
run() { local np="$1"; shift; OMP_NUM_THREADS=1 "$mpiexec" "${pre[@]}" -np "$np" "$exe" --preset bench --set grains=1000 --set steps=200 --threads 1 --quiet "$@"; }
for np in 1 2 4; do run "$np" --out "$work/np$np"; done
python3 - "$work" <<'PY'
import json, sys
w = sys.argv[1]
s = {n: json.load(open(f"{w}/np{n}/summary.json")) for n in (1, 2, 4)}
for n in (1, 2, 4):
    print(f"{n} rank(s): grains {s[n]['grains']}, bed top {s[n]['bed_ytop_m']*1e3:.3f} mm, phi {s[n]['solid_fraction_1_3mm']:.3f}, "
          f"{s[n]['particle_steps_per_second']:.3g} particle-steps/s")
    assert s[n]["ranks"] == n and s[n]["grains"] == 1000, (n, s[n]["ranks"], s[n]["grains"])
    assert abs(s[n]["bed_ytop_m"] - s[1]["bed_ytop_m"]) < 2.5e-4, ("bed top", n)
    assert abs(s[n]["solid_fraction_1_3mm"] - s[1]["solid_fraction_1_3mm"]) < 0.03, ("solid fraction", n)
    assert s[n]["particle_steps_per_second"] > 0
PY
if OMP_NUM_THREADS=1 "$mpiexec" "${pre[@]}" -np 2 "$exe" --preset smoke --quiet --out "$work/smoke" > "$work/smoke.log" 2>&1; then
  echo "a pour under mpirun was not refused"; exit 1
fi
grep -q "preset under mpirun" "$work/smoke.log" || { cat "$work/smoke.log"; exit 1; }
echo "lesdem-pile bench under mpirun: ok"
