# Full single-source ICH against CGAL's Surface_mesh_shortest_path (the peer,
# header-only, linked into this benchmark only).
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_executable(bench_ich bench_ich.cpp)
  target_link_libraries(bench_ich PRIVATE PatchSeg::host CGAL::CGAL gmp mpfr)
  target_include_directories(bench_ich PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(bench_ich PRIVATE PATCHSEG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  patchseg_warnings(bench_ich)
else()
  message(STATUS "CGAL not found: bench_ich is not built")
endif()
