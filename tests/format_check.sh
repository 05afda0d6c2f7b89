#!/usr/bin/env bash
# Fails when a tracked C or C++ file is not formatted with the repository's .clang-format.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.c' 2>/dev/null || find app core ui tests examples -name '*.cpp' -o -name '*.h' -o -name '*.c')
clang-format --dry-run -Werror "${files[@]}"
echo "${#files[@]} files formatted"
