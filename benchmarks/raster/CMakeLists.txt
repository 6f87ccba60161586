# The grid rasterizer on one mesh's real grid maps, beside its C++ reference.
add_executable(bench_raster bench_raster.cpp)
target_link_libraries(bench_raster PRIVATE PatchSeg::runtime_settings PatchSeg::pipeline CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(bench_raster PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_raster PRIVATE PATCHSEG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
patchseg_warnings(bench_raster)
