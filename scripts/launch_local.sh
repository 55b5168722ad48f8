#!/usr/bin/env bash
# Starts N local ranks of a floc command (train or pretrain) for data-parallel runs on one
# machine: each gets RANK, WORLD_SIZE, MASTER_ADDR=127.0.0.1 and a free MASTER_PORT, and
# writes <log-dir>/rank<R>.log (rank 0 also echoes to the terminal). Exits non-zero if any
# rank fails; a rank that dies makes the others fail within FLOC_DIST_TIMEOUT_S (default 45).
#
# Usage: scripts/launch_local.sh N [--threads-per-rank T] [--log-dir DIR] -- floc-args...
#   e.g. scripts/launch_local.sh 2 --threads-per-rank 1 -- train --config runs/bench/configs/model/f3loc_s.yaml --out runs/ddp
# Several machines: run on each, with the same WORLD_SIZE and MASTER_ADDR/MASTER_PORT of rank 0:
#   RANK=<r> WORLD_SIZE=<n> MASTER_ADDR=<host of rank 0> MASTER_PORT=29500 build/floc/cli/floc train ...
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ $# -ge 1 ] || { sed -n '2,11p' "$0"; exit 2; }
n="$1"; shift
[[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "launch_local.sh: N must be a positive integer (got '$n')" >&2; exit 2; }
threads=0 logs=""
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  case "$1" in
    --threads-per-rank) threads="$2"; shift 2 ;;
    --log-dir) logs="$2"; shift 2 ;;
    *) echo "launch_local.sh: unknown option '$1' (floc arguments go after --)" >&2; exit 2 ;;
  esac
done
[ "${1:-}" = "--" ] && shift
[ $# -ge 1 ] || { echo "launch_local.sh: no floc command after --" >&2; exit 2; }
floc="${FLOC_BIN:-$here/build/floc/cli/floc}"
[ -x "$floc" ] || { echo "launch_local.sh: $floc not built (scripts/setup.sh --target floc)" >&2; exit 2; }
logs="${logs:-$(mktemp -d /tmp/floc_ranks.XXXXXX)}"
mkdir -p "$logs"
port="${MASTER_PORT:-$(( 20000 + RANDOM % 30000 ))}"
pids=()
for ((r = 0; r < n; r++)); do
  if [ "$r" -eq 0 ]; then
    RANK=$r WORLD_SIZE=$n MASTER_ADDR=127.0.0.1 MASTER_PORT=$port "$floc" "$@" --threads "$threads" > >(tee "$logs/rank0.log") 2>&1 &
  else
    RANK=$r WORLD_SIZE=$n MASTER_ADDR=127.0.0.1 MASTER_PORT=$port "$floc" "$@" --threads "$threads" > "$logs/rank$r.log" 2>&1 &
  fi
  pids+=($!)
done
echo "launch_local.sh: $n ranks on 127.0.0.1:$port, logs in $logs" >&2
status=0
for ((r = 0; r < n; r++)); do
  if ! wait "${pids[$r]}"; then
    echo "launch_local.sh: rank $r failed (see $logs/rank$r.log)" >&2
    status=1
  fi
done
exit $status
