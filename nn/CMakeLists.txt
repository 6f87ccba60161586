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
  device_path.cpp
  gemm.cpp
  openblas_kernels.cpp
  init.cpp
  layers/conv3x3.cpp
  layers/conv_flops.cpp
  layers/relu.cpp
  layers/max_pool2x2.cpp
  layers/linear.cpp
  layers/batch_norm2d.cpp
  layers/softmax_cross_entropy.cpp
  layers/dropout.cpp
  layers/spectral_diffusion.cpp
  layers/weighted_softmax_cross_entropy.cpp
  layers/conv2d.cpp
  layers/residual_add.cpp
  layers/global_avg_pool.cpp
  grid_mirror.cpp
  optim/sgd.cpp
  optim/adam.cpp
)
# The networks (VGG16, ResNet50), checkpoints, the in-memory sample source, inference and the trainer.
target_sources(patchseg_nn PRIVATE
  optim/learning_rate_schedule.cpp
  models/network.cpp
  models/vgg16.cpp
  models/diffusion_net.cpp
  diffusion_net_checkpoint.cpp
  models/resnet50.cpp
  checkpoint.cpp
  memory_sample_source.cpp
  predict.cpp
  gradient_buckets.cpp
  trainer.cpp
)
# The MPI implementation of nn/communicator.hpp, apart so that nn builds without MPI.
if(PATCHSEG_WITH_MPI)
  add_library(patchseg_nn_mpi STATIC mpi_communicator.cpp)
  add_library(PatchSeg::nn_mpi ALIAS patchseg_nn_mpi)
  target_link_libraries(patchseg_nn_mpi PUBLIC PatchSeg::nn MPI::MPI_CXX)
  target_compile_definitions(patchseg_nn_mpi PUBLIC PATCHSEG_WITH_MPI)
  patchseg_warnings(patchseg_nn_mpi)
endif()
