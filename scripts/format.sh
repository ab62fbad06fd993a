#!/usr/bin/env bash
# Formats every tracked C and C++ file with clang-format (.clang-format at the root), or with
# --check reports the files that differ from it and exits non-zero (the CI pass). Uses
# Debian 12's clang-format 14, which scripts/setup.sh installs: other versions lay some
# constructs out differently.
set -euo pipefail
cd "$(dirname "$0")/.."
format=$(command -v clang-format-14 || command -v clang-format || true)
if [[ -z "$format" ]]; then
  echo "format: clang-format is not installed (scripts/setup.sh installs it)" >&2
  exit 1
fi
mapfile -t files < <(git ls-files '*.c' '*.cc' '*.h')
if [[ "${1:-}" == "--check" ]]; then
  "$format" --dry-run -Werror "${files[@]}"
  echo "format: ${#files[@]} files match .clang-format ($("$format" --version))"
else
  "$format" -i "${files[@]}"
fi
