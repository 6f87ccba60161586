#!/usr/bin/env bash
# install_test.sh BUILD_DIR: PatchSeg as a user gets it.
#  1. `cmake --install` to a temporary prefix: the executable, libpatchseg, its
#     header, the bundled model and the CMake package, with no path into the
#     source or build tree;
#  2. examples/ configured and built against that prefix alone, the way a
#     user's project finds the package (find_package(PatchSeg CONFIG));
#  3. with the source and build trees hidden (an empty tmpfs over each, in a
#     mount namespace of its own, where one can be made), the installed
#     `patchseg segment` and the example segment a generated mannequin from a
#     folder outside both, and agree label for label;
#  4. as root, the .deb that cpack makes depends on the libraries and an OpenCL
#     driver, installs with dpkg, segments the same mesh with /usr/bin/patchseg
#     and with the example built against /usr from that folder, and is removed.
set -euo pipefail
unset PATCHSEG_MODEL PATCHSEG_DEVICE
build="$(realpath "$1")"
root="$(realpath "$(dirname "$0")/../..")"
work="$(mktemp -d /tmp/patchseg-install.XXXXXX)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
seconds() { echo "$(($(date +%s) - start))s"; }
start=$(date +%s)

# 1. The install.
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for file in bin/patchseg include/patchseg/patchseg.hpp share/patchseg/models/default.psm \
            share/patchseg/models/default.json; do
  [ -f "$prefix/$file" ] || fail "the install has no $file"
done
library="$(find "$prefix" -name 'libpatchseg.so.*.*' -print -quit)"
[ -n "$library" ] || fail "the install has no libpatchseg.so"
config="$(find "$prefix" -name PatchSegConfig.cmake -print -quit)"
[ -n "$config" ] || fail "the install has no PatchSegConfig.cmake"
# Nothing installed names the trees it came from (kernels and model paths
# are embedded or found from the prefix); text files would show it too.
if grep -rlF -e "$build" -e "$root/" "$prefix" | grep -v '\.psm$'; then
  fail "installed files name the source or build tree (above)"
fi
echo "install: $(du -sh "$prefix" | cut -f1) in $prefix ($(seconds))"

# 2. The example against the installed package.
cmake -S "$root/examples" -B "$work/example-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  > "$work/example-configure.log" || { cat "$work/example-configure.log"; fail "examples/ did not configure"; }
cmake --build "$work/example-build" > "$work/example-build.log" 2>&1 ||
  { cat "$work/example-build.log"; fail "examples/ did not build against the install"; }
echo "example: built ($(seconds))"

# 3. Both programs from outside the trees, the trees hidden where possible.
mkdir "$work/elsewhere"
cat > "$work/segment_both.sh" <<SCRIPT
set -euo pipefail
cd "$work/elsewhere"
"$prefix/bin/patchseg" mannequin -o figure.obj --cell-size 0.1 > /dev/null
"$prefix/bin/patchseg" segment figure.obj -o cli.ply > cli.log 2>&1 || { cat cli.log; exit 1; }
"$work/example-build/part_areas" figure.obj api.ply > api.log 2>&1 || { cat api.log; exit 1; }
status=0
"$work/example-build/part_areas" "$work/elsewhere/no_such.obj" > missing.log 2>&1 || status=\$?
[ "\$status" -eq 3 ] || { echo "a missing mesh gave exit \$status, not 3"; cat missing.log; exit 1; }
SCRIPT
hide="mount -t tmpfs tmpfs '$root' && { [ ! -d '$build' ] || mount -t tmpfs tmpfs '$build'; }"
if [ "$(id -u)" -eq 0 ] && command -v mount > /dev/null && unshare --mount true 2> /dev/null; then
  unshare --mount bash -c "set -e; $hide; [ ! -e '$root/CMakeLists.txt' ]; bash '$work/segment_both.sh'" ||
    fail "segmenting with the source and build trees hidden"
  echo "segment: ran with the source and build trees hidden ($(seconds))"
else
  bash "$work/segment_both.sh" || fail "segmenting from outside the trees"
  echo "segment: ran outside the trees (not root: they stay visible) ($(seconds))"
fi
cd "$work/elsewhere"
grep -q "model $prefix/share/patchseg/models/default.psm" cli.log || fail "the CLI did not use the installed model: $(cat cli.log)"
grep -q "model $prefix/share/patchseg/models/default.psm" api.log || fail "the API did not use the installed model: $(cat api.log)"
for ext in vertex.txt face.txt confidence.txt; do
  cmp -s "cli.$ext" "api.$ext" || fail "the API's $ext differs from the command's"
done
[ -s api.png ] && [ -s api.ply ] || fail "the example wrote no picture or mesh"
# Every face labelled, the shares of the parts summing to the whole.
python3 - api.log << 'PY' || fail "the example's areas: $(cat api.log)"
import re, sys
shares = [float(s) for s in re.findall(r"^\S.*?\s+([0-9.]+)% of the area$", open(sys.argv[1]).read(), re.M)]
assert len(shares) == 8, shares
assert abs(sum(shares) - 100) < 0.1, sum(shares)
PY

# 4. The Debian package.
if [ "$(id -u)" -ne 0 ] || ! command -v dpkg > /dev/null; then
  echo "deb: skipped (needs root and dpkg)"
  echo "install test: ok ($(seconds))"
  exit 0
fi
if dpkg-query -W -f='${Status}' patchseg 2> /dev/null | grep -q "install ok installed"; then
  echo "deb: skipped (a patchseg package is installed already and is left alone)"
  echo "install test: ok ($(seconds))"
  exit 0
fi
(cd "$build" && cpack -G DEB -B "$work/deb" > "$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; fail "cpack"; }
deb="$(find "$work/deb" -maxdepth 1 -name 'patchseg_*.deb' -print -quit)"
[ -n "$deb" ] || fail "cpack made no .deb"
depends="$(dpkg-deb -f "$deb" Depends)"
for needed in libclblast ocl-icd-libopencl1 libopenblas 'pocl-opencl-icd | opencl-icd'; do
  grep -qF "$needed" <<< "$depends" || fail "the .deb does not depend on $needed: $depends"
done
echo "deb: $(basename "$deb"), $(du -h "$deb" | cut -f1), Depends: $depends ($(seconds))"
trap 'dpkg -P patchseg > /dev/null 2>&1 || true; rm -rf "$work"' EXIT
dpkg -i "$deb" > "$work/dpkg.log" 2>&1 || { cat "$work/dpkg.log"; fail "dpkg -i"; }
/usr/bin/patchseg segment figure.obj -o deb.ply > deb.log 2>&1 || { cat deb.log; fail "the packaged patchseg"; }
grep -q "model /usr/share/patchseg/models/default.psm" deb.log || fail "the package's model: $(cat deb.log)"
cmp -s cli.face.txt deb.face.txt || fail "the packaged patchseg gave other labels"
# The example against the package's /usr: its library finds the model there too.
cmake -S "$root/examples" -B "$work/example-deb" -DCMAKE_BUILD_TYPE=Release > "$work/example-deb.log" 2>&1 &&
  cmake --build "$work/example-deb" >> "$work/example-deb.log" 2>&1 ||
  { cat "$work/example-deb.log"; fail "examples/ did not build against the package"; }
grep -q "PatchSeg_DIR:PATH=/usr/lib/cmake/PatchSeg" "$work/example-deb/CMakeCache.txt" ||
  fail "examples/ did not find the package's /usr/lib/cmake/PatchSeg"
"$work/example-deb/part_areas" figure.obj deb_api.ply > deb_api.log 2>&1 || { cat deb_api.log; fail "the example on /usr"; }
grep -q "model /usr/share/patchseg/models/default.psm" deb_api.log || fail "the package's API model: $(cat deb_api.log)"
cmp -s cli.face.txt deb_api.face.txt || fail "the example on the package gave other labels"
dpkg -P patchseg > /dev/null
[ ! -e /usr/bin/patchseg ] || fail "dpkg -P left /usr/bin/patchseg"
echo "install test: ok ($(seconds))"
