#!/usr/bin/env bash
# Checks that an installed litstream runs on its own: `cmake --install BUILD --prefix P`, then
# P/bin/litstream serve, started from a folder outside the source tree with no LITSTREAM_*
# variables, serves its page, textures and shaders from P/share/litstream. The binary also
# knows the source tree (LITSTREAM_SOURCE_DATA_DIR), so every check is one the source tree
# cannot pass: a page file and a texture that exist only under P, and shaders broken only
# under P. Where a mount namespace is allowed, the source tree's shaders/, web_client/ and
# textures/ are also hidden from the server (empty tmpfs over them).
#
#   tests/install/test_install.sh BUILD_DIR SOURCE_DIR
#
# Exit 0 pass, 1 fail, 77 skipped (no curl).
set -euo pipefail
build=${1:?usage: test_install.sh BUILD_DIR SOURCE_DIR}
src=$(cd "${2:?usage: test_install.sh BUILD_DIR SOURCE_DIR}" && pwd -P)
slowdown=${LITSTREAM_TEST_SLOWDOWN:-1}

log() { echo "test_install: $*"; }
fail() {
  echo "test_install: FAIL: $*" >&2
  if [ -s "${tmp:-/nonexistent}/server.err" ]; then
    echo "--- server log (last 30 lines) ---" >&2
    tail -30 "$tmp/server.err" >&2
  fi
  exit 1
}

command -v curl >/dev/null || { echo "test_install: SKIP: needs curl" >&2; exit 77; }

# The server must find its data by itself: no LITSTREAM_DATA_DIR, LITSTREAM_WEB_ROOT, ...
while read -r var; do unset "$var"; done < <(compgen -e | grep '^LITSTREAM_' || true)

tmp=$(mktemp -d "${TMPDIR:-/tmp}/litstream-install.XXXXXX")
tmp=$(cd "$tmp" && pwd -P)
case "$tmp/" in "$src"/*) fail "temporary folder $tmp is inside the source tree $src" ;; esac
server_pid=""
cleanup() {
  if [ -n "$server_pid" ]; then kill -KILL "$server_pid" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

prefix=$tmp/prefix
data=$prefix/share/litstream
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1 ||
  { cat "$tmp/install.log" >&2; fail "cmake --install $build --prefix $prefix failed"; }
[ -x "$prefix/bin/litstream" ] || fail "no $prefix/bin/litstream after the install"
for d in shaders web_client textures; do
  [ -d "$data/$d" ] || fail "no $data/$d after the install"
done
log "installed into $prefix"

# Files that exist only under the prefix.
marker=$(printf '%s' "${tmp##*.}" | tr -cd 'a-zA-Z0-9' | tr 'A-Z' 'a-z')
page_file=install-check-$marker.txt
texture=installcheck$marker
printf 'installed page %s\n' "$marker" >"$data/web_client/$page_file"
cp "$data/textures/seigaiha.jpg" "$data/textures/$texture.jpg"
for d in shaders web_client textures; do
  [ ! -e "$src/$d/$page_file" ] && [ ! -e "$src/$d/$texture.jpg" ] || fail "marker found in $src/$d"
done

# How the server is started: from $tmp/cwd, with the source tree's data folders hidden when a
# private mount namespace can be made (as root, or as a user with user namespaces).
mask=()
for way in "unshare --mount --propagation private" \
           "unshare --user --map-root-user --mount --propagation private"; do
  read -ra try <<<"$way"
  if "${try[@]}" mount -t tmpfs -o size=64k litstream-hidden "$src/shaders" 2>/dev/null; then
    mask=("${try[@]}")
    break
  fi
done
if [ ${#mask[@]} -gt 0 ]; then
  log "hiding $src/{shaders,web_client,textures} from the server (${mask[*]})"
else
  log "no mount namespace here: the source tree stays visible; the checks below still fail if it is used"
fi
mkdir "$tmp/cwd"

start_server() {  # starts P/bin/litstream serve; sets server_pid and base (http://H:P)
  local cmd=("$prefix/bin/litstream" serve --host 127.0.0.1 --port 0)
  if [ ${#mask[@]} -gt 0 ]; then
    cmd=("${mask[@]}" bash -c 'src=$1; shift
      for d in shaders web_client textures; do
        mount -t tmpfs -o size=64k,mode=0555 litstream-hidden "$src/$d" || exit 98
      done
      exec "$@"' bash "$src" "${cmd[@]}")
  fi
  : >"$tmp/server.out"
  (cd "$tmp/cwd" && exec "${cmd[@]}") >"$tmp/server.out" 2>"$tmp/server.err" &
  server_pid=$!
  local deadline=$((SECONDS + 30 * slowdown))
  base=""
  while [ -z "$base" ]; do
    base=$(sed -n 's|^listening on \(http://[^ ]*\)$|\1|p' "$tmp/server.out" | head -1)
    [ -n "$base" ] && break
    kill -0 "$server_pid" 2>/dev/null || return 1
    [ $SECONDS -lt $deadline ] || fail "no 'listening on http://H:P' line within $((30 * slowdown)) s"
    sleep 0.1
  done
}

stop_server() {  # SIGTERM; the server must exit 0
  kill -TERM "$server_pid"
  local rc=0
  wait "$server_pid" || rc=$?
  server_pid=""
  [ $rc -eq 0 ] || fail "the server exited $rc after SIGTERM (expected 0)"
}

start_server || fail "P/bin/litstream serve exited before listening"
log "serving on $base"
get() { curl -sS -m $((30 * slowdown)) "$@"; }

# The page, from the prefix.
[ "$(get -o /dev/null -w '%{http_code}' "$base/")" = 200 ] || fail "GET / did not answer 200"
body=$(get "$base/$page_file") || fail "GET /$page_file failed"
[ "$body" = "installed page $marker" ] ||
  fail "GET /$page_file answered '$body', not the file installed under $data/web_client"

# The textures, from the prefix: listed in the schema and drawn.
get "$base/api/schema" >"$tmp/schema.json" || fail "GET /api/schema failed"
grep -q "\"$texture\"" "$tmp/schema.json" || fail "/api/schema does not list $data/textures/$texture.jpg"
grep -q '"seigaiha"' "$tmp/schema.json" || fail "/api/schema does not list the installed seigaiha texture"
code=$(get -o "$tmp/patch.json" -w '%{http_code}' -X PATCH -H 'Content-Type: application/merge-patch+json' \
         --data "{\"texture\":\"$texture\"}" "$base/api/params") || fail "PATCH /api/params failed"
[ "$code" = 200 ] || fail "PATCH texture=$texture answered $code: $(cat "$tmp/patch.json")"

# The shaders, from the prefix: a real frame.
code=$(get -o "$tmp/frame.jpg" -w '%{http_code}' "$base/api/frame.jpg?t=1") || fail "GET /api/frame.jpg failed"
[ "$code" = 200 ] || fail "GET /api/frame.jpg answered $code: $(head -c 300 "$tmp/frame.jpg")"
[ "$(head -c 2 "$tmp/frame.jpg" | od -An -tx1 | tr -d ' \n')" = ffd8 ] || fail "frame.jpg does not start with FF D8"
[ "$(tail -c 2 "$tmp/frame.jpg" | od -An -tx1 | tr -d ' \n')" = ffd9 ] || fail "frame.jpg does not end with FF D9"
log "GET / 200, /$page_file from the prefix, texture $texture listed and drawn, frame.jpg $(wc -c <"$tmp/frame.jpg") bytes"
stop_server
log "SIGTERM: exit 0"

# Shaders broken only under the prefix must break the installed server: it reads P's shaders.
for f in "$data"/shaders/*; do printf '#error broken only in the install prefix\n' >"$f"; done
if start_server; then
  code=$(get -o "$tmp/broken.jpg" -w '%{http_code}' "$base/api/frame.jpg") || code=failed
  stop_server
  [ "$code" != 200 ] || fail "a frame rendered although $data/shaders/ is broken: shaders came from elsewhere"
  log "with $data/shaders/ broken: frame.jpg answered $code"
else
  rc=0
  wait "$server_pid" || rc=$?
  server_pid=""
  [ $rc -ne 0 ] || fail "serve exited 0 before listening with a broken shader"
  log "with $data/shaders/ broken: serve refused to start (exit $rc)"
fi
grep -qF "$data/shaders/" "$tmp/server.err" || fail "the server's log does not name a shader under $data/shaders/"
log "PASS"
