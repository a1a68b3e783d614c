#!/usr/bin/env bash
# Fails when a tracked C++ file is not formatted as .clang-format says (Debian's clang-format 14).
# Fix with: git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
if ! git ls-files -z '*.cpp' '*.hpp' '*.h' | xargs -0 clang-format --style=file --dry-run --Werror; then
  echo "check-format: the files above are not clang-format clean (fix: git ls-files '*.cpp' '*.hpp' '*.h' | xargs clang-format -i)" >&2
  exit 1
fi
echo "check-format: every C++ file is clang-format clean"
