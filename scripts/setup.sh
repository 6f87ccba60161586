#!/usr/bin/env bash
# Installs the Debian packages PatchSeg builds, tests and benchmarks with.
# Idempotent: packages already present are left alone, and the script says
# which ones it installs.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  pocl-opencl-icd ocl-icd-opencl-dev opencl-clhpp-headers opencl-c-headers clinfo
  libclblast-dev clblast-utils
  libeigen3-dev libspectra-dev libopenmesh-dev
  catch2 libcli11-dev nlohmann-json3-dev
  libpng-dev
  libmaxflow-dev  # minimum cuts of the part-graph labelling
  libfreetype-dev fonts-dejavu-core  # host/render: text in the pictures (DejaVu Sans found at run time)
  libcgal-dev libopenblas-dev
  clang libclang-rt-14-dev libomp-dev  # scripts/fuzz.sh: libFuzzer and clang's OpenMP
  clang-format  # tests/layout/check_format.sh
  python3  # tests/tools: the scan generator and JSON checks
  libjs-three  # three.js r111, inlined into the result page (patchseg report, segment --html)
  chromium  # tests/tools/result_page_test.sh: the result page in a headless browser
  python3-venv python3-dev ccache  # scripts/test.sh: the Python module, pip install . in a venv
  dpkg-dev file  # cpack -G DEB: dpkg-shlibdeps for the dependencies, file to find the ELF files
  libopenmpi-dev openmpi-bin  # data-parallel training and sharded preprocessing under mpirun (docs/SCALE_OUT.md)
  xz-utils  # scripts/gpu_bundle.sh, scripts/gpu_check.sh: the bundle's archive
)

missing=()
for pkg in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
