#!/bin/sh
# Compiler launcher of the header surrogates (tests/CMakeLists.txt): runs the compile command
# with -fsyntax-only (every declaration and template definition is checked, nothing is
# generated) and leaves the empty object file the build expects.
# SPDX-License-Identifier: Apache-2.0
out=""
prev=""
for arg in "$@"; do
  if [ "$prev" = "-o" ]; then out="$arg"; fi
  prev="$arg"
done
"$@" -fsyntax-only || exit $?
[ -n "$out" ] && : >"$out"
