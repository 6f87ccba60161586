# Layer speed on the OpenCL device beside the C++ references.
add_executable(bench_layers bench_layers.cpp)
target_link_libraries(bench_layers PRIVATE PatchSeg::runtime_settings PatchSeg::nn PatchSeg::test_support CLI11::CLI11)
target_include_directories(bench_layers PRIVATE ${PROJECT_SOURCE_DIR})
patchseg_warnings(bench_layers)
