#!/bin/bash
# granctl_round_trip.sh [BUILD_DIR] [N]: the ack round trip of granctl
# against a real granflowd (issue 5): starts the daemon on
# config/tests/column_small.toml (closed, at rest, with a plate) in a private
# network namespace, sends N (default 20) commands one granctl process at a
# time (alternating pause/resume), and prints per-command round_trip_ms
# (command written -> its ack received), match_ms (start -> daemon matched)
# and the wall time of each granctl run, with p50/p90/max. On demand only.
#   tests/bench/granctl_round_trip.sh build 20
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$here/build}" && pwd)
n=${2:-20}
if [ -z "${GRANCTL_BENCH_IN_NETNS:-}" ]; then
  GRANCTL_BENCH_IN_NETNS=1 exec "$here/deploy/netns-launch" "$0" "$build" "$n"
fi
domain=199
log=$(mktemp)
"$build/bin/granflowd" --scene "$here/config/tests/column_small.toml" --unit silo --domain $domain \
  --set push.x_min=7 --set push.x_max=10 --set push.z_max=2 2>"$log" &
daemon=$!
trap 'kill $daemon 2>/dev/null; wait $daemon 2>/dev/null; rm -f "$log"' EXIT
"$build/bin/granctl" --domain $domain --timeout 60 state >/dev/null
out=$(mktemp)
for i in $(seq 1 "$n"); do
  if [ $((i % 2)) = 1 ]; then cmd=pause; else cmd=resume; fi
  start=$(date +%s%N)
  "$build/bin/granctl" --domain $domain --timeout 10 --json $cmd >>"$out"
  end=$(date +%s%N)
  echo "{\"wall_ns\": $((end - start))}" >>"$out"
done
python3 - "$out" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
acks = [l for l in lines if "result" in l]
walls = [l["wall_ns"] / 1e6 for l in lines if "wall_ns" in l]
assert all(a["result"] == "accepted" for a in acks), [a["result"] for a in acks]
def stats(name, xs):
    xs = sorted(xs)
    p = lambda q: xs[min(len(xs) - 1, int(q * len(xs)))]
    print(f"{name:>14}: p50 {xs[len(xs)//2]:8.3f}  p90 {p(0.9):8.3f}  max {xs[-1]:8.3f}  min {xs[0]:8.3f} ms  (n = {len(xs)})")
stats("round_trip_ms", [a["round_trip_ms"] for a in acks])
stats("match_ms", [a["match_ms"] for a in acks])
stats("granctl wall", walls)
PY
rm -f "$out"
