#!/usr/bin/env bash
# Formats every C++ file git tracks with .clang-format (clang-format 14, as
# Debian 12 ships it: another version formats some lines differently).
#   scripts/format.sh          rewrites the files in place
#   scripts/format.sh --check  changes nothing; fails naming each line that differs (.ci/run)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
cd "$root"
mapfile -t files < <(git ls-files '*.cpp' '*.h')
case "${1:-}" in
  "") clang-format-14 -i "${files[@]}" ;;
  --check)
    if ! clang-format-14 --dry-run --Werror "${files[@]}"; then
      echo "format: the files above differ from .clang-format; scripts/format.sh rewrites them." >&2
      exit 1
    fi ;;
  *) echo "format.sh: the only option is --check, not '$1'." >&2; exit 64 ;;
esac
