#!/usr/bin/env bash
# Check the code's style without changing anything: ruff's lint rules and its
# formatting (pyproject.toml [tool.ruff]) on the Python, clang-format
# (.clang-format) on the C++. Exits non-zero on any finding. The tools are the
# test extra's pinned versions: .venv's (tools/run_tests.sh makes it), else
# those on PATH. To apply the fixes and the formatting instead:
#   ruff check --fix DIRS; ruff format DIRS; clang-format -i FILES
set -euo pipefail
cd "$(dirname "$0")/.."

tool() {
  if [[ -x .venv/bin/$1 ]]; then
    echo ".venv/bin/$1"
  elif command -v "$1" >/dev/null; then
    command -v "$1"
  else
    echo "check_format: $1 not found (pip install '.[test]')" >&2
    return 1
  fi
}
ruff=$(tool ruff)
clang_format=$(tool clang-format)

python_dirs=(python tests tools benchmarks experiments fuzz)
mapfile -t cpp_files < <(find cpp bindings fuzz benchmarks -type f \
  \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cc' \) | LC_ALL=C sort)

status=0
"$ruff" check "${python_dirs[@]}" || status=1
"$ruff" format --check "${python_dirs[@]}" || status=1
"$clang_format" --dry-run --Werror "${cpp_files[@]}" || status=1
if ((status)); then
  echo "check_format: findings above" >&2
else
  echo "check_format: ruff and clang-format clean (${#cpp_files[@]} C++ files)"
fi
exit "$status"
