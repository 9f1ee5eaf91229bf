#!/usr/bin/env bash
# Fault injection for an example that checkpoints and resumes: the example, checkpointing
# often, is killed with SIGKILL at random moments (possibly while a checkpoint is being
# written) and resumed from whatever it left on disk, until it completes. Then the files
# named by --compare must equal, byte for byte, those of an uninterrupted run; and no resume
# may meet an unreadable checkpoint (every resume reads and verifies the one on disk: a
# refused file is exit status 2, and fails the test). A run that completes before all the
# kills are spent is compared too, then started again from an empty directory.
#
#   kill_and_resume.sh --exe EXE --work DIR --state FILE --compare "F1 F2 ..." [--kills N]
#                      [--delay MIN_MS:SPAN_MS] [--checkpointing "ARGS"] [--aim] -- COMMON_ARGS...
#
#   --state          the checkpoint file in the run directory: once it exists, a restart is
#                    --resume from that directory; before, the run starts again
#   --compare        output files compared with the uninterrupted run's
#   --kills          how many kills (default 6)
#   --delay          each kill comes MIN + uniform[0, SPAN) ms after the start (default 150:2500)
#   --checkpointing  arguments only the killed runs get (frequent checkpoints)
#   --aim            every other kill, after its delay, waits (up to 0.5 s) for the next write
#                    of the state file to begin (its temporary file to appear) and strikes then;
#                    a temporary file left behind shows the kill landed inside the write
#   COMMON_ARGS      the arguments of both runs (the example's --out is added here)
set -u
exe="" work="" state="" compare="" kills=6 delay_min=150 delay_span=2500 checkpointing="" aim=0
while [ $# -gt 0 ]; do
  case "$1" in
    --exe) exe="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --state) state="$2"; shift 2 ;;
    --compare) compare="$2"; shift 2 ;;
    --kills) kills="$2"; shift 2 ;;
    --delay) delay_min="${2%%:*}"; delay_span="${2##*:}"; shift 2 ;;
    --checkpointing) checkpointing="$2"; shift 2 ;;
    --aim) aim=1; shift ;;
    --) shift; break ;;
    *) echo "kill_and_resume.sh: unknown argument $1"; exit 1 ;;
  esac
done
if [ -z "$exe" ] || [ -z "$work" ] || [ -z "$state" ] || [ -z "$compare" ]; then
  echo "kill_and_resume.sh: --exe, --work, --state and --compare are required"; exit 1
fi
common=("$@")
read -r -a ckpt_args <<<"$checkpointing"
rm -rf "$work"
mkdir -p "$work"

t0=$(date +%s.%N)
"$exe" "${common[@]}" --out "$work/straight" >"$work/straight.log" 2>&1 || { echo "straight run failed"; cat "$work/straight.log"; exit 1; }
t1=$(date +%s.%N)
echo "uninterrupted run: $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') s"

run="$work/killed"
# Compares a completed run's files with the uninterrupted run's.
same_as_straight() {
  for f in $compare; do
    if ! cmp -s "$run/$f" "$work/straight/$f"; then
      echo "after $killed kills the run differs from the uninterrupted one ($f)"
      exit 1
    fi
  done
}
RANDOM=$$  # a different sequence of kill moments each time; each moment is printed
attempt=0
killed=0
cut_writes=0
completions=0
while :; do
  attempt=$((attempt + 1))
  if [ "$attempt" -gt $((2 * kills + 20)) ]; then echo "no completion after $attempt attempts"; exit 1; fi
  args=("${common[@]}" --out "$run" "${ckpt_args[@]}")
  [ -f "$run/$state" ] && args+=(--resume "$run")
  "$exe" "${args[@]}" >"$work/attempt$attempt.log" 2>&1 &
  pid=$!
  if [ "$killed" -lt "$kills" ]; then
    delay_ms=$((delay_min + RANDOM % delay_span))
    sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
    aimed=""
    if [ "$aim" -eq 1 ] && [ $((killed % 2)) -eq 1 ]; then
      aimed=", aimed at a write: none began within 0.5 s"
      until_us=$(( ${EPOCHREALTIME/./} + 500000 ))
      while [ "${EPOCHREALTIME/./}" -le "$until_us" ] && kill -0 "$pid" 2>/dev/null; do
        if compgen -G "$run/$state.tmp.$pid" >/dev/null; then
          kill -KILL "$pid"  # at once: the write lasts well under a millisecond
          aimed=", aimed at a write"
          break
        fi
      done
    fi
    kill -KILL "$pid" 2>/dev/null
  fi
  wait "$pid" 2>/dev/null
  rc=$?
  if [ "$rc" -eq 137 ]; then  # 128 + SIGKILL: it was still running
    killed=$((killed + 1))
    # An atomic write cut short leaves its temporary file (named after the killed process).
    cut=""
    if compgen -G "$run/*.tmp.$pid" >/dev/null; then cut=", inside a write"; cut_writes=$((cut_writes + 1)); fi
    echo "attempt $attempt: killed ${delay_ms} ms after the start$aimed ($( [ -f "$run/$state" ] && echo "$state on disk" || echo 'no state yet')$cut)"
    continue
  fi
  if [ "$rc" -ne 0 ]; then
    echo "attempt $attempt: exit status $rc"
    cat "$work/attempt$attempt.log"
    exit 1  # a resume refused what a killed run left (2), or crashed
  fi
  completions=$((completions + 1))
  same_as_straight
  if [ "$killed" -ge "$kills" ]; then
    echo "attempt $attempt: completed"
    break
  fi
  # It finished before the kills were used up: checked, then run again from nothing.
  echo "attempt $attempt: completed after $killed kills (bit-identical); starting again for the rest"
  rm -rf "$run"
done
echo "killed $killed times with SIGKILL ($cut_writes inside a write), resumed each time, $completions completed runs:" \
     "bit-identical to the uninterrupted run ($compare)"
