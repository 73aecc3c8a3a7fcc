#!/usr/bin/env bash
# Prints the Debian packages of a system (the litstream image) with their version and the
# licences their /usr/share/doc/PKG/copyright names, as Markdown table rows. Machine-readable
# (DEP-5) copyright files give their License: fields; for the others the licences are read
# from the text (marked "from the text"). The file itself is the authority.
#
#   podman run --rm --entrypoint bash -v "$PWD/docker/list-licenses.sh:/l.sh:ro" litstream /l.sh
#   docker/list-licenses.sh                        # this machine's installed packages
#   docker/list-licenses.sh --stdin < packages.txt # "PACKAGE VERSION" lines, this machine's files
set -euo pipefail
doc=${LITSTREAM_DOC_ROOT:-/usr/share/doc}

# The licence names of one copyright file, separated by "; ".
licences() {
  local f=$1
  if grep -q '^Format:.*copyright-format\|^Format-Specification:' "$f"; then
    sed -n 's/^License:[[:space:]]*\(.*[^[:space:]]\)[[:space:]]*$/\1/p' "$f" | awk '!seen[$0]++' |
      paste -sd ';' | sed 's/;/; /g'
    return
  fi
  # Free-form text: join it into one line and look for the usual phrasings.
  local text found=()
  text=$(tr -s ' \t\n' ' ' <"$f")
  grep -qiE 'GNU (Lesser|Library) General Public|LGPL' <<<"$text" && found+=(LGPL)
  grep -qiE 'GNU General Public|GNU GPL|common-licenses/GPL' <<<"$text" && found+=(GPL)
  grep -qi 'GCC Runtime Library Exception' <<<"$text" && found+=("GCC Runtime Library Exception")
  grep -qi 'Permission is hereby granted, free of charge' <<<"$text" && found+=(MIT)
  grep -qiE 'Permission to use, copy, modify,( and)? (and/or )?distribute' <<<"$text" && found+=(MIT-like)
  grep -qi 'Redistribution and use in source and binary forms' <<<"$text" && found+=(BSD)
  grep -qi 'public domain' <<<"$text" && found+=(public-domain)
  if [ ${#found[@]} -eq 0 ]; then echo "see the file"; return; fi
  local IFS=';'
  echo "${found[*]} (from the text)" | sed 's/;/; /g'
}

echo '| package | version | licences (`/usr/share/doc/PACKAGE/copyright`) |'
echo '|---|---|---|'
if [ "${1:-}" = --stdin ]; then
  cat
else
  dpkg-query -W -f='${db:Status-Abbrev} ${Package} ${Version}\n' | awk '$1 == "ii" { print $2, $3 }'
fi | sort | while read -r pkg version; do
  file=$doc/$pkg/copyright
  if [ -f "$file" ]; then
    echo "| $pkg | $version | $(licences "$file") |"
  else
    echo "| $pkg | $version | (no copyright file) |"
  fi
done
