#!/usr/bin/env bash
# ctest format_fast (issue 27 part 4): every tracked C++ file is as clang-format writes it with
# the project's .clang-format (`make format` rewrites them; `// clang-format off` ... `on` keeps a
# hand-aligned block). Exit 77 (skipped) outside a git checkout, where the file list is unknown.
set -euo pipefail
clang_format=${1:-clang-format}
cd "$(dirname "$0")/.."
git rev-parse --is-inside-work-tree >/dev/null 2>&1 || { echo "not a git checkout: skipped"; exit 77; }
git ls-files -z '*.cpp' '*.h' | xargs -0 "$clang_format" --dry-run --Werror
