cmake_minimum_required(VERSION 3.25)
project(PatchSeg VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PATCHSEG_BUILD_TOOLS "Build the patchseg command line" ${PROJECT_IS_TOP_LEVEL})
option(PATCHSEG_BUILD_TESTS "Build the Catch2 test suite" ${PROJECT_IS_TOP_LEVEL})
option(PATCHSEG_BUILD_BENCHMARKS "Build the benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(PATCHSEG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PATCHSEG_FUZZ
  "Build the libFuzzer targets of tests/fuzz (clang only; every target instrumented for fuzzing, ASan and UBSan)" OFF)
option(PATCHSEG_BUILD_PYTHON "Build the patchseg Python module (python/; pip install . turns it on)" OFF)
option(PATCHSEG_BUILD_API "Build libpatchseg, the public C++ API (include/patchseg/patchseg.hpp)" ON)
set(PATCHSEG_MPI AUTO CACHE STRING
  "Data-parallel training and sharded preprocessing under mpirun: AUTO (when MPI is found), ON, OFF")
set_property(CACHE PATCHSEG_MPI PROPERTY STRINGS AUTO ON OFF)
option(PATCHSEG_KERNELS_FROM_DISK
  "Read OpenCL sources from the source tree at run time instead of the embedded copies" OFF)

if(PATCHSEG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PATCHSEG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PATCHSEG_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "configure with CXX=clang++ (scripts/fuzz.sh does)")
  endif()
  # Coverage for libFuzzer and both sanitizers in every library; only the fuzz
  # targets link libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every library may end up in the shared libpatchseg (api/). Our symbols are
# never interposed, so calls inside a library stay direct and inlinable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PatchSegDependencies)
include(PatchSegEmbedKernels)
# PATCHSEG_WITH_MPI: MPI found (or required) and wanted; nn/CMakeLists.txt builds PatchSeg::nn_mpi.
set(PATCHSEG_WITH_MPI OFF)
if(NOT PATCHSEG_MPI STREQUAL "OFF")
  set(MPI_CXX_SKIP_MPICXX ON)  # MPI's C API from C++, without the C++ bindings
  if(PATCHSEG_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
  set(PATCHSEG_WITH_MPI ${MPI_CXX_FOUND})
endif()
message(STATUS "PatchSeg: MPI ${PATCHSEG_WITH_MPI}")

add_subdirectory(kernels)
add_subdirectory(host)
add_subdirectory(nn)
add_subdirectory(pipeline)
# tools/ also holds the settings library of every entry point (the tests' and
# benchmarks' mains, the Python module, the API), built whenever any of them is.
if(PATCHSEG_BUILD_TOOLS OR PATCHSEG_BUILD_TESTS OR PATCHSEG_BUILD_BENCHMARKS OR PATCHSEG_BUILD_PYTHON OR PATCHSEG_BUILD_API)
  add_subdirectory(tools)
endif()
if(PATCHSEG_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(PATCHSEG_BUILD_API)
  add_subdirectory(api)
endif()
if(PATCHSEG_BUILD_TESTS OR PATCHSEG_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)
endif()
if(PATCHSEG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(PATCHSEG_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)  # otherwise added by tests/
endif()
if(PATCHSEG_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# The Debian package of the install (cpack -G DEB in the build folder):
# library dependencies from dpkg-shlibdeps, and an OpenCL driver, PoCL's CPU
# device unless the machine has another.
# Installing (and cpack, which installs first) copies what is built and builds nothing more,
# so packaging the executable and the library does not wait for the tests and benchmarks.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(CPACK_PACKAGE_NAME patchseg)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Body-part segmentation of 3D human meshes (deep patch-based)")
set(CPACK_PACKAGE_CONTACT "PatchSeg maintainers")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "pocl-opencl-icd | opencl-icd")
include(CPack)
