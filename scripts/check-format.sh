#!/usr/bin/env bash
# Fails when a tracked C++ source differs from what clang-format makes of it (.clang-format at the
# top of the tree). Debian 12's clang-format 14 is the reference: other versions format some
# constructs differently, so they are refused rather than trusted. Fix a failure with
#     git ls-files '*.cpp' '*.hpp' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-format >/dev/null; then
  echo "check-format: clang-format is not installed (Debian package clang-format)" >&2
  exit 1
fi
version=$(clang-format --version)
case "$version" in
  *"version 14."*) ;;
  *) echo "check-format: needs clang-format 14 (Debian 12), found: $version" >&2; exit 1 ;;
esac
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
report=$(mktemp)
trap 'rm -f "$report"' EXIT
if ! clang-format --dry-run -Werror "${files[@]}" 2> "$report"; then
  places=$(grep 'error:' "$report" | grep -o '^[^:]*:[0-9]*' | sort -u)
  head -40 <<<"$places" >&2
  echo "check-format: $(wc -l <<<"$places") places in $(cut -d: -f1 <<<"$places" | sort -u | wc -l) files differ from clang-format (above, first 40)" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
