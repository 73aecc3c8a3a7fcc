#!/usr/bin/env bash
# Installs the Debian packages litstream needs that are missing: `build` for building and
# serving, `test` adds what the test suite needs (GoogleTest, Chromium, Node.js, clang).
set -euo pipefail
want=${1:-build}

packages=(cmake g++ make pkg-config libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
          libopengl-dev libglm-dev libjpeg62-turbo-dev libboost-dev libboost-program-options-dev libturbojpeg0-dev
          nlohmann-json3-dev libpng-dev
          glslang-tools)  # glslangValidator: the shader checker's GLSL front end (server/shader/)
if [ "$want" = test ]; then
  # ccache: the builds (scripts/build.sh, scripts/sanitize.sh) recompile only what
  # changed since the last run on this machine, in any clone. lld: the sanitizer builds' linker.
  packages+=(libgtest-dev chromium clang libclang-rt-14-dev lld ccache)
  command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo=sudo
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
