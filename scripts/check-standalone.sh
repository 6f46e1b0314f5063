#!/usr/bin/env bash
# Checks that the repository stands alone for someone who clones it (docs/style.md
# "Comments"): no tracked file refers to a file outside the repository. Run by ctest as
# RepositoryStandsAlone (tests/CMakeLists.txt); exits 1 and lists the lines when one does.
# Usage: scripts/check-standalone.sh [SOURCE_DIR]
#
# Caught: a citation of the old specification (the word SPEC in capitals, e.g. a section mark
# or its file name), the old style file (STYLE.md), the paper's text (shared/reference), any
# other path into the folder beside the clone (../shared/...), and absolute /work/ paths.
# What they said now lives in docs/ (docs/references.md, docs/style.md, docs/files.md, ...).
#
# Allowed: ../shared/validation. The independent validation set is a data input, not part of
# the repository: the user passes it (`stereodock validate --set DIR`), and the tests, CI and
# scripts that use it look for it there (or at STEREODOCK_VALIDATION_DIR) and skip when it is
# absent (docs/validation.md states its layout and conventions).
#
# Not searched: fuzz/corpus/ (fuzzer inputs, some of them mutated copies of our config files,
# named by their content's hash) and this script, which names the patterns.
set -euo pipefail
root="${1:-$(cd "$(dirname "$0")/.." && pwd)}"
cd "$root"
self="scripts/check-standalone.sh"
pattern='(^|[^A-Za-z0-9_])SPEC([^A-Za-z0-9_]|$)|STYLE\.md|shared/reference|\.\./shared(?!/validation)|/work/'

if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  list_files() { git ls-files -z; }
else  # an exported tree without git: every file but the build and output folders
  list_files() {
    find . \( -path ./.git -o -path ./build -o -path ./out \) -prune -o -type f -print0 | sed -z 's|^\./||'
  }
fi

hits=$(list_files | grep -zv -e '^fuzz/corpus/' -e "^${self}\$" |
       xargs -0 -r grep -nIP -- "$pattern" 2> /dev/null || true)
if [ -n "$hits" ]; then
  echo "check-standalone: these lines refer to files outside the repository; write what the"
  echo "reader needs into docs/ and point there (see the header of $self):"
  echo "$hits"
  exit 1
fi
echo "check-standalone: no reference outside the repository ($(list_files | tr -cd '\0' | wc -c) files)"
