#!/usr/bin/env bash
# The bad-input sweep of an example program's --set keys, driven by a table kept beside the
# program's tests (one row per key), so a key cannot be added without its row:
#   sweep_keys.sh PROGRAM TABLE [ARGS...]      (ARGS: e.g. --preset smoke)
# `PROGRAM ARGS --check` lists the keys the program reads; the table must have exactly those.
# Row: `key kind [refused...] [~name]`. Every value is given alone with --check (validate and
# build the scene, write nothing), under a time limit:
#   real   nan and "x" always refused; inf -inf neg (-1) zero tiny (1e-300) huge (1e300)
#          refused when listed, otherwise accepted
#   int    1.5 and "x" always refused; neg (-1) zero huge (99999999999) refused when listed
#   choice "nonsense" refused
#   text   free text or a path, not swept (the row's comment says why)
# Refused: exit status 2 and the message names the key (or `~name`, the library's name for
# it). Accepted: exit status 0. Nothing may appear in the --out folder.
set -uo pipefail
prog=$1 table=$2
shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out="$tmp/out"
limit=${LESDEM_SWEEP_TIMEOUT:-30}

listing=$("$prog" "$@" --check --quiet --out "$out" 2>"$tmp/err")
rc=$?
keys=$(sed -n 's/^parameters valid; keys: *//p' <<<"$listing")
if [[ $rc -ne 0 || -z $keys ]]; then
  echo "FAIL: $prog $* --check: exit $rc, no key list: $(cat "$tmp/err")"
  exit 1
fi

fails=0 runs=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
declare -A row_kind row_refused row_name
while read -r key kind rest; do
  [[ -z ${key:-} || $key == \#* ]] && continue
  rest=${rest%%#*}
  name=$key refused=""
  for w in $rest; do
    if [[ $w == ~* ]]; then name=${w#\~}; else refused+=" $w"; fi
  done
  row_kind[$key]=$kind row_refused[$key]="$refused " row_name[$key]=$name
done <"$table"

for k in $keys; do [[ -n ${row_kind[$k]:-} ]] || fail "key '$k' has no row in $table"; done
for k in "${!row_kind[@]}"; do [[ " $keys " == *" $k "* ]] || fail "row '$k' of $table is not a key of $prog"; done

# try KEY VALUE EXPECT(refused|accepted)
try() {
  local key=$1 value=$2 expect=$3 name=${row_name[$1]}
  runs=$((runs + 1))
  local rc
  timeout "$limit" "$prog" "${args[@]}" --check --quiet --out "$out" --set "$key=$value" >/dev/null 2>"$tmp/err"
  rc=$?
  local msg
  msg=$(head -c 300 "$tmp/err")
  if [[ $expect == refused ]]; then
    if [[ $rc -ne 2 ]]; then fail "$key=$value: expected refused (exit 2), got exit $rc ${msg:+: $msg}"
    elif [[ $msg != *"$name"* ]]; then fail "$key=$value: refused, but the message does not name '$name': $msg"; fi
  elif [[ $rc -ne 0 ]]; then
    fail "$key=$value: expected accepted (exit 0), got exit $rc${msg:+: $msg}"
  fi
  if [[ -e $out ]]; then fail "$key=$value: --check wrote $(find "$out" | head -3 | tr '\n' ' ')"; rm -rf "$out"; fi
}
args=("$@")
try_cls() {  # key class value
  local key=$1 cls=$2 value=$3
  if [[ ${row_refused[$key]} == *" $cls "* ]]; then try "$key" "$value" refused; else try "$key" "$value" accepted; fi
}

for k in $keys; do
  [[ -n ${row_kind[$k]:-} ]] || continue
  case ${row_kind[$k]} in
    real)
      try "$k" nan refused; try "$k" x refused
      try_cls "$k" inf inf; try_cls "$k" -inf -inf; try_cls "$k" neg -1; try_cls "$k" zero 0
      try_cls "$k" tiny 1e-300; try_cls "$k" huge 1e300 ;;
    int)
      try "$k" 1.5 refused; try "$k" x refused
      try_cls "$k" neg -1; try_cls "$k" zero 0; try_cls "$k" huge 99999999999 ;;
    choice) try "$k" nonsense refused ;;
    text) ;;
    *) fail "row '$k': unknown kind '${row_kind[$k]}'" ;;
  esac
done

n_keys=$(wc -w <<<"$keys")
echo "$(basename "$prog") $*: $n_keys keys, $runs values tried, $fails not as tabled"
[[ $fails -eq 0 ]]
