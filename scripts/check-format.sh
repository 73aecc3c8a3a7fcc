#!/usr/bin/env bash
# Checks that the C++ sources (server/, tests/: *.cpp, *.hpp) are formatted as .clang-format says:
# lists the files that are not and exits 1. Changes nothing; `clang-format -i FILE` fixes one.
# CI runs it first (scripts/test.sh). CLANG_FORMAT picks the binary (default clang-format).
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format=${CLANG_FORMAT:-clang-format}
command -v "$clang_format" >/dev/null || { echo "check-format: $clang_format not found" >&2; exit 2; }

mapfile -d '' files < <(find server tests -path tests/e2e/node_modules -prune -o \
                          -type f \( -name '*.cpp' -o -name '*.hpp' \) -print0 | sort -z)
# One clang-format for every file; each place it would change is an error naming the file.
status=0
out=$("$clang_format" --style=file --dry-run --Werror "${files[@]}" 2>&1) || status=$?
mapfile -t bad < <(printf '%s\n' "$out" | sed -n 's/^\([^:]*\.[ch]pp\):[0-9]*:[0-9]*: error: .*/\1/p' | sort -u)
if [ $status -ne 0 ] && [ ${#bad[@]} -eq 0 ]; then
  printf '%s\n' "$out" | tail -20 >&2
  echo "check-format: $clang_format failed (exit $status)" >&2
  exit 2
fi
if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format: ${#bad[@]} of ${#files[@]} files are not formatted (clang-format -i fixes them):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
