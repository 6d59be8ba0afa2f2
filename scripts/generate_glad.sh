#!/usr/bin/env bash
# Regenerates the committed GL loader in lib/gl/glad/ (glad2 from PyPI, offline: --reproducible
# uses the specification bundled with glad instead of fetching the latest). GL 3.3 core, no
# extensions: see README ("GPU skinning") for why 3.3.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet "glad2==2.0.8"
rm -rf lib/gl/glad
glad --quiet --reproducible --api "gl:core=3.3" --extensions "" --out-path lib/gl/glad c
echo "generated lib/gl/glad"
