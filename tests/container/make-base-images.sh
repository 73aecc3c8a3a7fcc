#!/usr/bin/env bash
# Makes the local base images debian:bookworm and debian:bookworm-slim with debootstrap from
# the host's configured Debian mirror and `podman import`, for machines that reach no image
# registry. Does nothing for an image that already exists (pass --force to remake both).
#
#   tests/container/make-base-images.sh [--force]
#
# debian:bookworm      debootstrap --variant=minbase (what the official image is built from)
# debian:bookworm-slim the same tree without docs, man pages and locales, with dpkg told to
#                      leave them out of every later install (as the official -slim image)
# Both get the mirror's bookworm, bookworm-updates and bookworm-security suites in
# /etc/apt/sources.list.d/debian.sources and no apt lists (so a Dockerfile runs apt-get update).
set -euo pipefail

force=0
[ "${1:-}" = --force ] && force=1
podman=(podman ${LITSTREAM_PODMAN_GLOBAL_OPTS:---runtime runc --cgroup-manager cgroupfs})

have_image() { "${podman[@]}" image exists "$1"; }
if [ $force -eq 0 ] && have_image docker.io/library/debian:bookworm &&
   have_image docker.io/library/debian:bookworm-slim; then
  exit 0
fi

command -v debootstrap >/dev/null || {
  echo "make-base-images: installing debootstrap" >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap >&2
}

# The mirror this host's apt uses (deb822 or one-line format); deb.debian.org otherwise.
mirror=""
security=""
for f in /etc/apt/sources.list.d/*.sources; do
  [ -f "$f" ] || continue
  while read -r key value _; do
    [ "$key" = "URIs:" ] || continue
    case "$value" in
      *security*) [ -n "$security" ] || security=$value ;;
      *) [ -n "$mirror" ] || mirror=$value ;;
    esac
  done <"$f"
done
if [ -z "$mirror" ] && [ -f /etc/apt/sources.list ]; then
  mirror=$(awk '$1 == "deb" && $2 !~ /security/ { print $2; exit }' /etc/apt/sources.list)
fi
mirror=${mirror:-http://deb.debian.org/debian}
security=${security:-${mirror%/debian}/debian-security}
echo "make-base-images: mirror $mirror, security $security" >&2

work=$(mktemp -d /var/tmp/litstream-rootfs.XXXXXX)
trap 'rm -rf "$work"' EXIT
root=$work/rootfs

# debootstrap of one suite takes a few minutes; keep the .debs between runs.
cache=${LITSTREAM_CONTAINER_CACHE:-/var/cache/litstream-container}/debootstrap-debs
mkdir -p "$cache"
debootstrap --variant=minbase --cache-dir="$cache" bookworm "$root" "$mirror" >"$work/log" 2>&1 || {
  tail -30 "$work/log" >&2
  echo "make-base-images: debootstrap failed" >&2
  exit 1
}

# apt configuration as in the official images.
rm -f "$root/etc/apt/sources.list"
cat >"$root/etc/apt/sources.list.d/debian.sources" <<EOF
Types: deb
URIs: $mirror
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: $security
Suites: bookworm-security
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
cat >"$root/etc/apt/apt.conf.d/docker-clean" <<'EOF'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
EOF
echo 'Acquire::Languages "none";' >"$root/etc/apt/apt.conf.d/docker-no-languages"
echo 'Apt::AutoRemove::SuggestsImportant "false";' >"$root/etc/apt/apt.conf.d/docker-autoremove-suggests"
rm -rf "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/*.bin "$root"/var/cache/apt/archives/*.deb \
       "$root"/var/log/* "$root"/tmp/* "$root"/root/.bash_history
: >"$root/etc/hostname"
: >"$root/etc/resolv.conf"

import() {  # DIR NAME
  tar -C "$1" --numeric-owner --xattrs -c . |
    "${podman[@]}" import --quiet --change 'CMD ["bash"]' --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
      - "$2" >/dev/null
  echo "make-base-images: made $2" >&2
}
import "$root" docker.io/library/debian:bookworm

# -slim: what debuerreotype's slimify does.
cat >"$root/etc/dpkg/dpkg.cfg.d/docker" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/lintian/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
EOF
find "$root/usr/share/doc" -mindepth 1 -not -name copyright -not -type d -delete
find "$root/usr/share/doc" -mindepth 1 -type d -empty -delete
rm -rf "$root"/usr/share/man/* "$root"/usr/share/groff/* "$root"/usr/share/info/* \
       "$root"/usr/share/lintian/* "$root"/usr/share/linda/*
find "$root/usr/share/locale" -mindepth 1 -maxdepth 1 -not -name locale.alias -exec rm -rf {} +
import "$root" docker.io/library/debian:bookworm-slim
