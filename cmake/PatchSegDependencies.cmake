# Every dependency is a Debian package; scripts/setup.sh installs them.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(OpenCL REQUIRED)
find_package(CLBlast REQUIRED)
find_package(Spectra REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)  # host/render: text in the pictures (libfreetype-dev)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
# OpenBLAS: the GEMMs of CPU devices (nn/gemm.hpp) and the benchmarks' peer.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PATCHSEG_OPENBLAS REQUIRED IMPORTED_TARGET openblas)
# Boykov-Kolmogorov minimum cuts: the part-graph labelling (host/eval/part_graph.hpp).
pkg_check_modules(PATCHSEG_MAXFLOW REQUIRED IMPORTED_TARGET maxflow)

# OpenCL C++ bindings: target OpenCL 1.2 so PoCL and every GPU driver work.
if(NOT TARGET PatchSeg::OpenCL)
  add_library(PatchSeg::OpenCL INTERFACE IMPORTED)
  target_link_libraries(PatchSeg::OpenCL INTERFACE OpenCL::OpenCL)
  target_compile_definitions(PatchSeg::OpenCL INTERFACE
    CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120
    CL_HPP_ENABLE_EXCEPTIONS CL_TARGET_OPENCL_VERSION=120)
endif()

# Warnings for the project's own targets.
function(patchseg_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
endfunction()
