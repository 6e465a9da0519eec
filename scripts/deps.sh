#!/usr/bin/env bash
# Installs the Debian 12 packages imgtool needs to build, test and run its demo.
# The one list of dependencies: README's two commands and .ci/run all call this script.
# Only packages that are missing are installed; nothing but Debian packages is downloaded.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  libopenimageio-dev openimageio-tools
  libopencolorio-dev
  libopenexr-dev
  libpng-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  imagemagick ghostscript libxml2-dev
  libqoi-dev
  libcharls-dev libwebp-dev libjxl-dev libavcodec-dev
  liblcms2-dev libimagequant-dev
  libturbojpeg0-dev libjpeg-turbo-progs
  libtinyobjloader-dev libembree-dev libtbb-dev povray
  libosmesa6-dev libgl-dev
  clang libclang-rt-14-dev
  parallel
  chromium chromium-driver python3-selenium
  # the Python module (apps/python) for Debian's /usr/bin/python3, its tests and notebooks
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-matplotlib
  python3-nbclient python3-nbformat python3-ipykernel
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PACKAGES[@]} packages present" >&2
  exit 0
fi

echo "deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
