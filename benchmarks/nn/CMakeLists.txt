# GEMM speed of the VGG16 layers: CLBlast untuned, CLBlast tuned and OpenBLAS
# (the peer, linked into this benchmark only).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PATCHSEG_OPENBLAS IMPORTED_TARGET openblas)
endif()
if(TARGET PkgConfig::PATCHSEG_OPENBLAS)
  add_executable(bench_vgg_gemm bench_vgg_gemm.cpp)
  target_link_libraries(bench_vgg_gemm PRIVATE PatchSeg::host PkgConfig::PATCHSEG_OPENBLAS)
  target_include_directories(bench_vgg_gemm PRIVATE ${PROJECT_SOURCE_DIR})
  patchseg_warnings(bench_vgg_gemm)
else()
  message(STATUS "OpenBLAS (pkg-config openblas) not found: bench_vgg_gemm is not built")
endif()
