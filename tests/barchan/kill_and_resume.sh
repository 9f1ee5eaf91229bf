#!/usr/bin/env bash
# Fault injection: the smoke barchan, checkpointing every ~0.1 s of wall time, is killed with
# SIGKILL at random moments (in the spin-up, the pour, the coupled phase, or while a checkpoint
# is being written) and resumed from whatever it left on disk, until it completes. Then its
# final fluid state, final bed and dune series must equal, byte for byte, those of an
# uninterrupted run; and no resume may meet an unreadable checkpoint (exit status 2).
#   kill_and_resume.sh EXE WORKDIR [KILLS]
set -u
exe="$1"
work="$2"
kills="${3:-6}"
rm -rf "$work"
mkdir -p "$work"
common=(--preset smoke --threads 1 --quiet --set spinup_from= --set t_end=0.06 --set fixed_bed=0)

"$exe" "${common[@]}" --out "$work/straight" >"$work/straight.log" 2>&1 || { echo "straight run failed"; cat "$work/straight.log"; exit 1; }

run="$work/killed"
RANDOM=$$  # a different sequence of kill moments each time; each moment is printed
attempt=0
killed=0
while :; do
  attempt=$((attempt + 1))
  if [ "$attempt" -gt $((kills + 20)) ]; then echo "no completion after $attempt attempts"; exit 1; fi
  args=("${common[@]}" --out "$run" --set checkpoint_minutes=0.0015)
  # Resume when the coupled phase has left its state; otherwise start again (the example
  # reuses the spin-up field and pile it finds complete in the directory).
  [ -f "$run/state.bin" ] && args+=(--resume "$run")
  "$exe" "${args[@]}" >"$work/attempt$attempt.log" 2>&1 &
  pid=$!
  if [ "$killed" -lt "$kills" ]; then
    delay_ms=$((150 + RANDOM % 2500))
    sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
    if kill -0 "$pid" 2>/dev/null; then
      kill -KILL "$pid"
      wait "$pid" 2>/dev/null
      killed=$((killed + 1))
      echo "attempt $attempt: killed after ${delay_ms} ms ($( [ -f "$run/state.bin" ] && echo 'state.bin on disk' || echo 'no state yet'))"
      continue
    fi
  fi
  wait "$pid"
  rc=$?
  if [ "$rc" -eq 0 ]; then
    echo "attempt $attempt: completed"
    break
  fi
  echo "attempt $attempt: exit status $rc"
  cat "$work/attempt$attempt.log"
  exit 1  # a resume refused what a killed run left (2), or crashed
done

for f in fluid.bin bed_final.vti dune.csv; do
  if ! cmp -s "$run/$f" "$work/straight/$f"; then
    echo "after $killed kills the run differs from the uninterrupted one ($f)"
    exit 1
  fi
done
echo "killed $killed times with SIGKILL, resumed each time: bit-identical to the uninterrupted run"
