# All descriptors of a ~12k-vertex human mesh, part by part; the eigen solver's
# peer is Spectra's own shift-invert operator (SparseLU), linked here directly.
add_executable(bench_descriptors bench_descriptors.cpp)
target_link_libraries(bench_descriptors PRIVATE PatchSeg::host Spectra::Spectra nlohmann_json::nlohmann_json)
target_include_directories(bench_descriptors PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(bench_descriptors PRIVATE PATCHSEG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
patchseg_warnings(bench_descriptors)
