#!/usr/bin/env bash
# Writes the skinbake(1) man page from the built binary's own help (help2man), one section per
# subcommand, so the page cannot drift from the options. Usage: man_page.sh SKINBAKE OUTPUT
set -euo pipefail
bin=$1 out=$2
include=$(mktemp)
trap 'rm -f "$include"' EXIT
{
  echo "[EXIT STATUS]"
  echo "0 success, 1 a comparison found a regression, 2 bad usage or bad input asset,"
  echo "3 no usable GL context, 4 an output could not be written."
  echo "[SUBCOMMANDS]"
  for sub in info render weights bake diff; do
    echo ".SS $sub"
    echo ".nf"
    "$bin" "$sub" --help | sed -e "s|$bin|skinbake|g" -e 's/\\/\\\\/g' -e 's/^\./\\\&./'
    echo ".fi"
  done
} >"$include"
help2man --no-info --no-discard-stderr --name "headless batch baker for skinned, animated assets" \
  --version-string "skinbake $("$bin" --version)" --include "$include" --output "$out" "$bin"
