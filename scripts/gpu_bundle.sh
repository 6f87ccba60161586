#!/usr/bin/env bash
# gpu_bundle.sh [BUILD] [BUNDLE]: gathers, on this Debian build machine, what
# scripts/gpu_check.sh needs on a GPU machine that runs another Linux image,
# reaches no network and receives only the source tree (at most 64 MiB), in
# BUNDLE/bundle.tar.xz (gpu_check.sh unpacks it; OpenBLAS alone is 35 MiB
# unpacked) beside BUNDLE/manifest.json. The archive holds
#   bin/              patchseg, the device-dependent test programs and the
#                     benchmarks, stripped
#   root/            the Debian packages of their runtime libraries (glibc and
#                     its loader included, so the binaries run on an older
#                     image too) and of CLBlast's tuners, from apt-get download,
#                     unpacked with dpkg -x (documentation left out)
#   icd/             nvidia.icd naming libnvidia-opencl.so.1, the NVIDIA
#                     driver's OpenCL library (gpu_check.sh points
#                     OCL_ICD_VENDORS here)
#   share/           the bundled model
#   manifest.json  packages, binaries, the build's source folder, sizes
# BUILD defaults to build/, BUNDLE to gpu_bundle/ (ignored by git).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
bundle="${2:-$root/gpu_bundle}"
programs=(tools/patchseg tests/nn/test_nn tests/nn/layers/test_nn_layers tests/nn/models/test_nn_models
          tests/nn/optim/test_nn_optim tests/host/cl/test_host_cl tests/host/raster/test_host_raster_cl
          tests/host/grid_maps/test_host_grid_maps
          benchmarks/nn/bench_vgg16 benchmarks/raster/bench_raster)
# The runtime libraries of the programs (ldd of patchseg and the tests), the
# ICD loader, and clblast-utils for tools/tune_clblast.sh.
packages=(libc6 libstdc++6 libgcc-s1 libgomp1 libgfortran5 libquadmath0 zlib1g libbrotli1 libpng16-16t64
          libfreetype6 libmaxflow0 libopenmesh1 ocl-icd-libopencl1 libclblast1 libopenblas0-pthread clblast-utils)
for program in "${programs[@]}"; do
  [ -x "$build/$program" ] || { echo "gpu_bundle: $build/$program is not built (scripts/build.sh)" >&2; exit 1; }
done
rm -rf "$bundle"
final="$bundle"
bundle="$final/stage"
mkdir -p "$bundle/bin" "$bundle/root" "$bundle/icd" "$bundle/share/patchseg/models" "$bundle/debs"
for program in "${programs[@]}"; do
  strip --strip-unneeded -o "$bundle/bin/$(basename "$program")" "$build/$program"
done
cp "$root/models/default.psm" "$bundle/share/patchseg/models/"
# Package names differ between Debian releases (libpng16-16t64 after the
# 64-bit time_t move): take the first that apt knows.
resolved=()
for package in "${packages[@]}"; do
  for candidate in "$package" "${package%t64}"; do
    if apt-cache show "$candidate" > /dev/null 2>&1; then
      resolved+=("$candidate")
      break
    fi
  done
done
(cd "$bundle/debs" && apt-get download "${resolved[@]}" > /dev/null)
for deb in "$bundle"/debs/*.deb; do dpkg -x "$deb" "$bundle/root"; done
# What the programs do not load: documentation, locales, iconv modules, the
# C library's tools, LAPACK, the tuners tools/tune_clblast.sh does not run.
rm -rf "$bundle/root/usr/share" "$bundle/root/usr/lib/x86_64-linux-gnu/gconv" "$bundle/root/usr/libexec" \
  "$bundle/root/sbin" "$bundle/root/usr/sbin" "$bundle/root/etc" "$bundle/root/usr/lib/x86_64-linux-gnu/libbrotlienc"* \
  "$bundle/root/usr/lib/x86_64-linux-gnu/openblas-pthread/liblapack"*
tuners="$(awk -F'|' '/^[a-z_]+\|[a-z_]+\|[0-9.]+\|/ { print "clblast_tuner_" $2 }' "$root/tools/tune_clblast.sh")"
for file in "$bundle"/root/usr/bin/*; do
  grep -qx "$(basename "$file")" <<< "$tuners" || rm -f "$file"
done
rm -rf "$bundle/debs"
# ocl-icd reads one library name per .icd file.
echo "libnvidia-opencl.so.1" > "$bundle/icd/nvidia.icd"
unpacked="$(du -sb "$bundle" | cut -f1)"
python3 - "$bundle" "$build" "$root" "$unpacked" "${resolved[@]}" <<'PY'
import json, pathlib, subprocess, sys
bundle, build, source, size = pathlib.Path(sys.argv[1]), sys.argv[2], sys.argv[3], int(sys.argv[4])
packages = {}
for name in sys.argv[5:]:
    out = subprocess.run(["dpkg-query", "-W", "-f=${Version}", name], capture_output=True, text=True)
    packages[name] = out.stdout or "downloaded"
manifest = {"source_dir": source, "build_dir": build, "unpacked_bytes": size,
            "binaries": sorted(p.name for p in (bundle / "bin").iterdir()),
            "packages": packages}
(bundle / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
PY
tar -C "$bundle" -cJf "$final/bundle.tar.xz" .
cp "$bundle/manifest.json" "$final/"
rm -rf "$bundle"
bytes="$(du -sb "$final" | cut -f1)"
echo "gpu_bundle: $final, $((bytes / 1024 / 1024)) MiB ($bytes bytes; $((unpacked / 1024 / 1024)) MiB unpacked)"
