#!/bin/bash
# Container health check: GET /healthz on the loopback with bash's /dev/tcp (no curl in the
# slim image); healthy when the status line says 200. Port: $LITSTREAM_PORT (default 8080).
set -u
port=${LITSTREAM_PORT:-8080}
exec 3<>"/dev/tcp/127.0.0.1/$port" || exit 1
printf 'GET /healthz HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n' >&3
IFS= read -r -t 4 status <&3 || exit 1
case "$status" in
  "HTTP/1."[01]" 200 "*) exit 0 ;;
  *) echo "healthz: ${status%$'\r'}" >&2; exit 1 ;;
esac
