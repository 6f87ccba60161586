# The network library: tensors, layers with their reference oracles, VGG16,
# optimizer, checkpoints and the trainer, on the OpenCL runtime of host/cl.
add_library(patchseg_nn STATIC)
add_library(PatchSeg::nn ALIAS patchseg_nn)
target_include_directories(patchseg_nn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(patchseg_nn PUBLIC PatchSeg::host clblast
                      PRIVATE nlohmann_json::nlohmann_json ${PATCHSEG_ZSTD})
patchseg_warnings(patchseg_nn)
target_sources(patchseg_nn PRIVATE
  nn_placeholder.cpp
)
