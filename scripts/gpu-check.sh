#!/usr/bin/env bash
# One command for a GPU machine: build (or take a prebuilt bundle), show that EGL picked the NVIDIA
# device, run the render pixel tests on it, bench, and print the README's table. See
# docs/performance.md, "GPU check (scripts/gpu-check.sh)".
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

usage() {
  cat <<'EOF'
usage: scripts/gpu-check.sh [--build-dir DIR | --prebuilt DIR] [--allow-software] [--quick]
                            [--seconds N] [--out DIR]
       scripts/gpu-check.sh --bundle DIR [--build-dir DIR]

Builds litstream (Release, build-gpu/), checks through /healthz that EGL took the NVIDIA GPU,
runs the render pixel tests, runs the bench and writes a Markdown table of its figures.
  --build-dir DIR   use this existing build folder, do not build
  --prebuilt DIR    run a bundle made by --bundle (for a machine without the build dependencies)
  --bundle DIR      build (or take --build-dir), copy what the check runs and the shared libraries
                    it needs (not glibc, not GL/EGL) into DIR, and stop
  --allow-software  accept a renderer that is not NVIDIA (a dry run: NOT a GPU result)
  --quick           pass --quick to the bench (a smoke run)
  --seconds N       the bench's window per server point (its default: 4)
  --out DIR         log, healthz.json, bench.json, bench.txt, table.md (default build-gpu/gpu-check)
  -h, --help        this text
EOF
}

die() { echo "gpu-check: FAIL: $*" >&2; exit 1; }

build_dir='' prebuilt='' bundle='' allow_software=0 quick=0 seconds='' out="$root/build-gpu/gpu-check"
while (($#)); do
  case $1 in
    --build-dir) build_dir=$(realpath "${2:?--build-dir needs DIR}"); shift ;;
    --prebuilt) prebuilt=$(realpath "${2:?--prebuilt needs DIR}"); shift ;;
    --bundle) bundle=$(realpath -m "${2:?--bundle needs DIR}"); shift ;;
    --allow-software) allow_software=1 ;;
    --quick) quick=1 ;;
    --seconds) seconds=${2:?--seconds needs N}; shift ;;
    --out) out=$(realpath -m "${2:?--out needs DIR}"); shift ;;
    -h | --help) usage; exit 0 ;;
    *) echo "gpu-check: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
  shift
done
[[ -n $prebuilt && -n $build_dir$bundle ]] && die "--prebuilt does not go with --build-dir or --bundle"
[[ -z $build_dir || -f $build_dir/CMakeCache.txt ]] || die "$build_dir is no CMake build folder"

# Every step's time, printed at the end.
times=()
step() {
  local name=$1 t0=$SECONDS; shift
  echo; echo "== $name"
  "$@"
  times+=("$(printf '%-12s %4d s' "$name" $((SECONDS - t0)))")
}

# The render tests that draw pixels on the GPU: against the CPU Phong formula (render_pixels_test,
# its tests PixelTest.*, Deformation.*), and determinism, animation, multisampling, textures, shader
# errors (render_behaviour_test: RendererTest.*, Shader*.*, Texture*.*, RendererTextures.*).
test_names=(render_pixels_test render_behaviour_test)

build() {
  build_dir="$root/build-gpu"
  # Only what the check runs: the whole suite would not fit the time on a small machine.
  cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DLITSTREAM_BUILD_TESTS=ON >/dev/null ||
    die "CMake could not configure (Boost, TurboJPEG, libpng, glm, GTest, nlohmann-json dev packages missing?
  offline: make a bundle on Debian 12 with 'scripts/gpu-check.sh --bundle DIR' and run --prebuilt DIR here"
  cmake --build "$build_dir" -j"$(nproc)" --target litstream "${test_names[@]}"
}

# A glibc or GL library is the machine's own; everything else ldd lists is copied.
is_system_lib() {
  [[ $1 =~ ^(libc|libm|libmvec|libpthread|libdl|librt|libresolv|libutil|libanl)\.so|^ld-linux ||
     $1 =~ ^lib(EGL|GL|GLES|OpenGL|GLdispatch|GLX) ]]
}
# The highest symbol version (GLIBC_2.34 -> 2.34) the files need.
max_version() { grep -aoh "${1}_[0-9.]*[0-9]" "${@:2}" | sed "s/^${1}_//" | sort -uV | tail -1; }

make_bundle() {
  [[ ! -e $bundle || -f $bundle/manifest || -z $(ls -A "$bundle") ]] ||
    die "$bundle exists and is no bundle: not overwriting it"
  rm -rf "$bundle"; mkdir -p "$bundle"/{bin,tests,lib/cxx,share/litstream}
  cp "$build_dir/litstream" "$bundle/bin/"
  for t in "${test_names[@]}"; do cp "$build_dir/tests/unit/render/$t" "$bundle/tests/"; done
  cp -r "$root"/{shaders,textures,web_client} "$bundle/share/litstream/"
  # Debug info is not needed to run (the symbol table stays, for backtraces).
  strip --strip-debug "$bundle"/bin/* "$bundle"/tests/*
  local name path
  while read -r name path; do
    is_system_lib "$name" && continue
    # libstdc++/libgcc_s apart: the run uses the machine's own where it is new enough.
    if [[ $name == libstdc++* || $name == libgcc_s* ]]; then cp -L "$path" "$bundle/lib/cxx/$name"
    else cp -L "$path" "$bundle/lib/$name"; fi
  done < <(ldd "$bundle"/bin/* "$bundle"/tests/* | awk '$2 == "=>" && $3 ~ /^\// {print $1, $3}' | sort -u)
  # The tests open shaders/ and textures/ under the source folder compiled into them.
  cat >"$bundle/manifest" <<EOF
source_dir=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build_dir/CMakeCache.txt")
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$build_dir/CMakeCache.txt")
glibc=$(max_version GLIBC "$bundle"/bin/* "$bundle"/tests/* "$bundle"/lib/*.so*)
glibc_cxx=$(max_version GLIBC "$bundle"/lib/cxx/*)
glibcxx=$(max_version GLIBCXX "$bundle"/bin/* "$bundle"/tests/* "$bundle"/lib/*.so*)
made=$(date -u +%FT%TZ) on $(sed -n 's/^PRETTY_NAME=//p' /etc/os-release | tr -d '"')
EOF
  du -h "$bundle"/lib/*.so* "$bundle"/lib/cxx/*; cat "$bundle/manifest"
  [[ $(manifest build_type "$bundle") == Release ]] ||
    echo "note: not a Release build: its bench figures are not the README's"
  echo "bundle: $bundle, $(du -sh "$bundle" | cut -f1) ($(du -sh "$bundle/lib" | cut -f1) of libraries)"
}

manifest() { sed -n "s/^$1=//p" "${2:-$prebuilt}/manifest"; }
ver_lt() { [[ $1 != "$2" && $(printf '%s\n' "$1" "$2" | sort -V | head -1) == "$1" ]]; }
created_links=()

use_bundle() {
  [[ -f $prebuilt/manifest ]] || die "$prebuilt is no bundle (no manifest): make one with --bundle"
  local source_dir glibc glibc_cxx glibcxx have sys_cxx d
  source_dir=$(manifest source_dir) glibc=$(manifest glibc) glibc_cxx=$(manifest glibc_cxx)
  glibcxx=$(manifest glibcxx)
  have=$(getconf GNU_LIBC_VERSION | awk '{print $2}')
  ver_lt "$have" "$glibc" && die "the bundle needs glibc >= $glibc, this machine has $have"
  export LD_LIBRARY_PATH="$prebuilt/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  sys_cxx=$({ PATH=$PATH:/sbin:/usr/sbin ldconfig -p || true; } |
    awk '/libstdc\+\+\.so\.6 .*x86-64/ {print $NF; exit}')
  if [[ -n $sys_cxx ]] && grep -qa "GLIBCXX_$glibcxx" "$sys_cxx"; then
    echo "libstdc++: this machine's $sys_cxx (has GLIBCXX_$glibcxx)"
  else
    ver_lt "$have" "$glibc_cxx" &&
      die "no libstdc++ with GLIBCXX_$glibcxx here, and the bundle's needs glibc >= $glibc_cxx (have $have)"
    echo "libstdc++: the bundle's"; LD_LIBRARY_PATH="$prebuilt/lib/cxx:$LD_LIBRARY_PATH"
  fi
  echo "bundle: $(manifest build_type), made $(manifest made); LD_LIBRARY_PATH=$LD_LIBRARY_PATH"
  for d in shaders textures; do
    [[ -e $source_dir/$d ]] && continue
    { mkdir -p "$source_dir" && ln -s "$prebuilt/share/litstream/$d" "$source_dir/$d"; } ||
      die "the tests read $source_dir/$d (compiled in) and it could not be made here"
    created_links+=("$source_dir/$d"); echo "made $source_dir/$d -> the bundle's, for the tests"
  done
}

check_libraries() {
  local f missing
  for f in "$bin" "${tests[@]}"; do [[ -x $f ]] || die "$f is missing (not built?)"; done
  missing=$(ldd "$bin" "${tests[@]}" 2>&1 | grep -E 'not found|error' | sort -u || true)
  [[ -z $missing ]] || die "libraries missing:
$missing
  (GL/EGL come from this machine: the NVIDIA driver and the glvnd loaders libEGL.so.1, libOpenGL.so.0)"
  # Some images mount the driver's EGL vendor file outside glvnd's search path.
  local vendor=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
  if [[ -z ${__EGL_VENDOR_LIBRARY_FILENAMES:-} && -f $vendor ]] &&
     ! ls /usr/share/glvnd/egl_vendor.d/*nvidia* /etc/glvnd/egl_vendor.d/*nvidia* >/dev/null 2>&1; then
    export __EGL_VENDOR_LIBRARY_FILENAMES=$vendor; echo "EGL vendor: $vendor"
  fi
  echo "libraries: all found ($(ldd "$bin" | grep -cE '=> /') for litstream)"
  if command -v nvidia-smi >/dev/null; then
    nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader
  else echo "nvidia-smi: not on this machine"; fi
}

server_pid='' tee_pid=''
cleanup() {
  [[ -n $server_pid ]] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null
  local l; for l in "${created_links[@]}"; do rm -f "$l"; done
  # The log's last lines (a FAIL) must reach the terminal before the script returns.
  [[ -n $tee_pid ]] && exec >&- 2>&- && wait "$tee_pid"
  return 0
}
trap cleanup EXIT

healthz() {
  "$bin" serve --host 127.0.0.1 --port 0 >"$out/server.out" 2>"$out/server.log" & server_pid=$!
  local url='' i
  for ((i = 0; i < 300; i++)); do
    url=$(grep -o 'listening on http://127\.0\.0\.1:[0-9]*' "$out/server.out" | cut -d' ' -f3) && break
    kill -0 "$server_pid" 2>/dev/null || { cat "$out/server.log" >&2; die "the server exited before it listened"; }
    sleep 0.1
  done
  [[ -n $url ]] || die "the server did not print 'listening on' within 30 s"
  # No proxy (the server is on loopback); prints the three fields and keeps the document.
  gl_renderer=$(python3 - "$url/healthz" "$out/healthz.json" <<'PY'
import json, sys, urllib.request as u
body = u.build_opener(u.ProxyHandler({})).open(sys.argv[1], timeout=30).read()
open(sys.argv[2], "wb").write(body)
h = json.loads(body)
for k in ("egl_path", "gl_renderer", "gl_version"): print(f"{k}: {h[k]}", file=sys.stderr)
print(h["gl_renderer"])
PY
) || die "GET $url/healthz failed"
  kill "$server_pid"; wait "$server_pid" || true; server_pid=''
  grep 'EGL path' "$out/server.log" || true
  if [[ $gl_renderer != *NVIDIA* ]]; then
    ((allow_software)) || die "GL_RENDERER is '$gl_renderer', not an NVIDIA GPU: EGL did not pick the NVIDIA device
  (is the driver's EGL vendor file there? LITSTREAM_EGL_DEVICE=N picks device N; --allow-software for a dry run)"
    echo "renderer: '$gl_renderer' -- software, accepted by --allow-software: NOT a GPU result"
  fi
}

run_tests() {
  local t
  for t in "${tests[@]}"; do
    "$t" --gtest_brief=1 || die "$(basename "$t") failed on '$gl_renderer' (its output is above)"
  done
}

bench() {
  local args=(--sections 'bare,e2e,latency,fanout,rooms' --json "$out/bench.json")
  ((quick)) && args+=(--quick)
  [[ -n $seconds ]] && args+=(--seconds "$seconds")
  echo "litstream bench ${args[*]}"
  "$bin" bench "${args[@]}" | tee "$out/bench.txt" || die "the bench failed (its output is above)"
}

card() {
  if [[ $gl_renderer != *NVIDIA* ]]; then echo "software rendering, NOT a GPU result"
  elif command -v nvidia-smi >/dev/null; then
    nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | head -1 | sed 's/, /, driver /'
  else echo "$gl_renderer"; fi
}

table() {
  python3 - "$out/bench.json" "$(card)" "$(date -u +%F)" >"$out/table.md" <<'PY'
import json, sys
b, card, day = json.load(open(sys.argv[1])), sys.argv[2], sys.argv[3]
m, e2e = b["machine"], {e["size"]: e["fps"] for e in b.get("e2e", [])}
print(f"**{card}** (GL_RENDERER {m['gl_renderer']}; {m['cpu']}; `litstream bench`"
      f"{' --quick' if m['quick'] else ''}, {m['window_seconds']:g} s per server point; {day})\n")
print("| size | bare loop fps | draw ms | readback ms | encode ms | end to end fps |\n|---|---|---|---|---|---|")
for r in b.get("bare", []):
    e = f"{e2e[r['size']]:.1f}" if r["size"] in e2e else "-"
    ms = " | ".join(f"{r[k]['median_ms']:.2f}" for k in ("draw", "readback", "encode"))
    print(f"| {r['size']} | {r['fps']:.1f} | {ms} | {e} |")
print("\n(medians of one thread's frames; end to end: the real server, one WebSocket viewer, uncapped)\n")
rows = []
if l := b.get("latency"):
    rows.append((f"a change → the first frame with it, {l['size']} / {l['fps']} fps",
                 f"p50 {l['p50_ms']:.1f} ms, p95 {l['p95_ms']:.1f} ms"))
for key, n, what in (("fanout", "viewers", "viewers of one room"), ("rooms", "rooms", "rooms, one viewer each")):
    if rs := b.get(key):
        col = lambda k, f: " / ".join(f.format(r[k]) for r in rs)
        rows.append((f"{col(n, '{}')} {what}, 640x480 / 30 fps: lowest fps",
                     f"{col('min_fps', '{:.1f}')} (server {col('server_cpu_cores', '{:.2f}')} cores)"))
if rows:
    print("| what | result |\n|---|---|\n" + "\n".join(f"| {w} | {r} |" for w, r in rows))
PY
  cat "$out/table.md"
}

mkdir -p "$out"
exec > >(tee "$out/log.txt") 2>&1; tee_pid=$!
echo "gpu-check: $(date -u +%FT%TZ), $(uname -n), $(nproc) CPUs, output in $out"
if [[ -n $prebuilt ]]; then
  step bundle use_bundle
  bin=$prebuilt/bin/litstream tests=("${test_names[@]/#/$prebuilt/tests/}")
else
  [[ -n $build_dir ]] || step build build
  echo "build: $build_dir ($(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$build_dir/CMakeCache.txt"))"
  bin=$build_dir/litstream tests=("${test_names[@]/#/$build_dir/tests/unit/render/}")
  [[ -z $bundle ]] || { step bundle make_bundle; printf '%s\n' "${times[@]}"; exit 0; }
fi
step libraries check_libraries
step healthz healthz
step tests run_tests
step bench bench
step table table
echo; echo "== times"; printf '%s\n' "${times[@]}"; printf '%-12s %4d s\n' total "$SECONDS"
[[ $gl_renderer == *NVIDIA* ]] && echo "gpu-check: PASS on $gl_renderer" ||
  echo "gpu-check: dry run passed on '$gl_renderer' -- NOT a GPU result"
