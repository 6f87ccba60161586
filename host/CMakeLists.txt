# The host library: everything from reading a mesh to the grids fed to the
# network. Each module folder adds its sources in its own CMakeLists.txt.
add_library(patchseg_host STATIC)
add_library(PatchSeg::host ALIAS patchseg_host)
target_include_directories(patchseg_host PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(patchseg_host
  PUBLIC Eigen3::Eigen PatchSeg::OpenCL PatchSeg::kernels clblast OpenMP::OpenMP_CXX
  PRIVATE OpenMeshCore OpenMeshTools Spectra::Spectra nlohmann_json::nlohmann_json PNG::PNG ${PATCHSEG_ZSTD})
patchseg_warnings(patchseg_host)

foreach(module core mesh dataset eval cl geodesic geometry patch param grid_maps descriptors raster render)
  add_subdirectory(${module})
endforeach()
