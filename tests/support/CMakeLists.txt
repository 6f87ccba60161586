# Code that only tests and benchmarks use: the op descriptions (shapes,
# tolerances, FLOP counts) that drive both the layer tests and bench_layers.
add_library(patchseg_test_support STATIC op_description.cpp)
add_library(PatchSeg::test_support ALIAS patchseg_test_support)
target_include_directories(patchseg_test_support PUBLIC ${PROJECT_SOURCE_DIR})
patchseg_warnings(patchseg_test_support)
