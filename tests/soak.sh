#!/usr/bin/env bash
# Soak run (not in CI): a server under connection churn for LITSTREAM_SOAK_SECONDS (600),
# printing its RSS and fd/thread counts every 30 s; fails when RSS grows more than
# LITSTREAM_SOAK_RSS_KIB (51200) or fds more than 8 over the first sample.
#   tests/soak.sh [path/to/litstream]     (default build/litstream)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/litstream}
seconds=${LITSTREAM_SOAK_SECONDS:-600}
rss_bound=${LITSTREAM_SOAK_RSS_KIB:-51200}
log=$(mktemp)
"$bin" serve --host 127.0.0.1 --port 0 >"$log" 2>/dev/null &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -f "$log"' EXIT
for _ in $(seq 100); do grep -q 'listening on' "$log" && break; sleep 0.1; done
port=$(sed -n 's/.*listening on http:\/\/[^:]*:\([0-9]*\).*/\1/p' "$log" | head -1)
[ -n "$port" ] || { echo "server did not start"; exit 1; }
base=http://127.0.0.1:$port

sample() {
  local rss fds threads
  rss=$(awk '/VmRSS/ {print $2}' /proc/$pid/status)
  fds=$(ls /proc/$pid/fd | wc -l)
  threads=$(ls /proc/$pid/task | wc -l)
  echo "$rss $fds $threads"
}

# One round of churn: WebSocket viewers that read a little and vanish, HTTP requests,
# patches, snapshots, MJPEG viewers cut off mid-stream.
churn() {
  python3 - "$port" <<'PY'
import base64, os, socket, sys
port = int(sys.argv[1])
for i in range(20):
    s = socket.create_connection(("127.0.0.1", port), timeout=5)
    key = base64.b64encode(os.urandom(16)).decode()
    room = "/ws" if i % 2 else "/api/rooms/soak-%d/ws" % (i % 4)
    s.sendall(("GET %s HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               "Sec-WebSocket-Key: %s\r\nSec-WebSocket-Version: 13\r\n\r\n" % (room, key)).encode())
    try:
        s.recv(65536)
    except OSError:
        pass
    s.close()
PY
  for i in $(seq 10); do
    curl -s -o /dev/null "$base/healthz"
    curl -s -o /dev/null -X PATCH -H 'Content-Type: application/merge-patch+json' \
         --data "{\"material\":{\"shininess\":$((i * 10))}}" "$base/api/params"
  done
  curl -s -o /dev/null "$base/api/frame.jpg?t=1.5"
  curl -s -o /dev/null --max-time 0.5 "$base/stream.mjpg" || true
}

churn; sleep 2
read -r rss0 fds0 threads0 < <(sample)
echo "t=0s rss=${rss0}KiB fds=$fds0 threads=$threads0"
start=$(date +%s); next=$((start + 30)); status=0; rounds=0
while [ $(( $(date +%s) - start )) -lt "$seconds" ]; do
  churn
  rounds=$((rounds + 1))
  if [ "$(date +%s)" -ge "$next" ]; then
    read -r rss fds threads < <(sample)
    echo "t=$(( $(date +%s) - start ))s rss=${rss}KiB fds=$fds threads=$threads"
    next=$((next + 30))
  fi
done
sleep 3
read -r rss fds threads < <(sample)
echo "end rss=${rss}KiB (start ${rss0}) fds=$fds (start $fds0) threads=$threads (start $threads0)"
# A round: 20 WebSocket viewers, 10 health checks, 10 patches, a snapshot, an MJPEG viewer.
echo "rounds $rounds: $((rounds * 42)) connections in $(( $(date +%s) - start )) s"
if [ "$rss" -gt $((rss0 + rss_bound)) ]; then echo "FAIL: RSS grew by $((rss - rss0)) KiB"; status=1; fi
if [ "$fds" -gt $((fds0 + 8)) ]; then echo "FAIL: fds grew from $fds0 to $fds"; status=1; fi
if [ "$threads" -gt "$threads0" ]; then echo "FAIL: threads grew from $threads0 to $threads"; status=1; fi
kill -TERM $pid; wait $pid || { echo "FAIL: server exit status $?"; status=1; }
trap 'rm -f "$log"' EXIT
[ $status -eq 0 ] && echo "soak OK"
exit $status
