#!/bin/sh
# Prints, one per line, the COUNT libraries in LIBRARY's dependency closure (ldd) with the most
# symbol relocations (those ld.so must look up), most first. lib/CMakeLists.txt links
# them into the image codec module ahead of OpenImageIO, so that they come first in the module's
# lookup scope: ld.so resolves each relocation by walking that scope from the front, and a
# library late in it (Debian's libgdal is the 165th of 260 in OpenImageIO's own order) pays that
# walk for each of its tens of thousands of relocations (bench/PERFORMANCE.md "Start-up").
# Prints nothing when ldd or readelf is missing: the order is a speed-up, never a requirement.
#   heavy_libraries.sh LIBRARY COUNT
set -u
library=$1 count=$2
command -v ldd >/dev/null 2>&1 && command -v readelf >/dev/null 2>&1 || exit 0
# The C and C++ runtimes are in every program's global scope, searched first anyway.
ldd "$library" 2>/dev/null | awk '$2 == "=>" && $3 ~ /^\// { print $3 }' |
  grep -v -E '/lib(c|m|stdc\+\+|gcc_s)\.so' | while read -r dependency; do
  # From the dynamic section alone: the relocation tables' bytes (24 per entry) less the
  # relative relocations, which need no lookup.
  readelf -dW "$dependency" 2>/dev/null | awk -v path="$dependency" '
    /\(RELASZ\)|\(PLTRELSZ\)/ { bytes += $3 }
    /\(RELACOUNT\)/ { relative = $3 }
    END { print int(bytes / 24) - relative, path }'
done | sort -rn | head -n "$count" | awk '$1 > 0 { print $2 }'
