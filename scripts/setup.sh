#!/usr/bin/env bash
# Installs every Debian 12 package that building and benchmarking skinbake needs, and with
# --test what only the test suite needs too: Slurm, munge and GNU parallel (tests/scheduler) and
# the Python venv with usd-core (scripts/test.sh asks for it; building and the example need
# neither a scheduler nor PyPI). Idempotent: when everything is already installed it only checks.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git ca-certificates python3
  clang-format
  libtinygltf-dev libstb-dev nlohmann-json3-dev
  libassimp-dev libpugixml-dev
  libglm-dev
  libopenimageio-dev openimageio-tools libssl-dev libisal-dev zlib1g-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev fonts-dejavu-core
  libegl-dev libegl1-mesa-dev libgl-dev libosmesa6-dev libgl1-mesa-dri libglx-mesa0
  libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  glslang-tools
  help2man dpkg-dev file
  clang libclang-rt-14-dev
  python3-venv
)
# Test-only: the schedulers tests/scheduler runs skinbake under;
# ffmpeg/ffprobe check render --video's files.
TEST_PACKAGES=(slurm-wlm munge parallel ffmpeg)
TESTS=0
case ${1:-} in
  --test | --test-venv) TESTS=1 ;;  # --test-venv: the flag's earlier name
  "") ;;
  *) echo "usage: scripts/setup.sh [--test]" >&2; exit 2 ;;
esac
[ $TESTS = 1 ] && PACKAGES+=("${TEST_PACKAGES[@]}")

# Test-only Python packages, in a venv of their own: usd-core (OpenUSD's Python bindings; Debian 12
# packages no OpenUSD) reads back the USD caches that tests/e2e/cli_usd_test.cpp bakes, and
# pycocotools (the COCO API) the keypoint files of tests/e2e/cli_annotations_test.cpp.
VENV=${SKINBAKE_TEST_VENV:-/opt/skinbake/test-venv}
PYTHON_PACKAGES=(usd-core==26.11 pycocotools==2.0.8)
install_test_venv() {
  [ $TESTS = 1 ] || return 0
  if "$VENV/bin/python" -c "import pxr.Usd, pycocotools.coco" 2>/dev/null; then return; fi
  echo "setup: installing ${PYTHON_PACKAGES[*]} into $VENV"
  mkdir -p "$(dirname "$VENV")"
  [ -x "$VENV/bin/python" ] || /usr/bin/python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q --disable-pip-version-check "${PYTHON_PACKAGES[@]}"
}

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  install_test_venv
  exit 0
fi

echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: must run as root to install packages (try: sudo $0)" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
install_test_venv
echo "setup: done"
