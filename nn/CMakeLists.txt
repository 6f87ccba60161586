# The network library: tensors, layers with their reference oracles, VGG16,
# optimizer, checkpoints and the trainer, on the OpenCL runtime of host/cl.
# It knows nothing of meshes: the pipeline layer (pipeline/) feeds it samples.
add_library(patchseg_nn STATIC)
add_library(PatchSeg::nn ALIAS patchseg_nn)
target_include_directories(patchseg_nn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(patchseg_nn PUBLIC PatchSeg::host_cl clblast
                      PRIVATE nlohmann_json::nlohmann_json PkgConfig::PATCHSEG_OPENBLAS)
patchseg_warnings(patchseg_nn)
target_sources(patchseg_nn PRIVATE
  tensor.cpp
  gemm.cpp
  openblas_kernels.cpp
  init.cpp
  layers/conv3x3.cpp
  layers/relu.cpp
  layers/max_pool2x2.cpp
  layers/linear.cpp
  layers/batch_norm2d.cpp
  layers/softmax_cross_entropy.cpp
  layers/dropout.cpp
  layers/conv2d.cpp
  layers/residual_add.cpp
  layers/global_avg_pool.cpp
  grid_mirror.cpp
  optim/sgd.cpp
)
# The networks (VGG16, ResNet50), checkpoints, the in-memory sample source, inference and the trainer.
target_sources(patchseg_nn PRIVATE
  optim/learning_rate_schedule.cpp
  models/network.cpp
  models/vgg16.cpp
  models/resnet50.cpp
  checkpoint.cpp
  memory_sample_source.cpp
  predict.cpp
  trainer.cpp
)
