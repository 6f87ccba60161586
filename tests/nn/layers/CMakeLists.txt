# Every layer (nn/layers/) against its reference (nn/layers/reference/), by
# finite differences and on edge sizes.
patchseg_add_test(test_nn_layers SOURCES
  conv3x3_test.cpp
  conv_flops_test.cpp
  relu_test.cpp
  max_pool2x2_test.cpp
  linear_test.cpp
  batch_norm2d_test.cpp
  softmax_cross_entropy_test.cpp
  dropout_test.cpp
  spectral_diffusion_test.cpp
  weighted_softmax_cross_entropy_test.cpp
  conv2d_test.cpp
  residual_add_test.cpp
  global_avg_pool_test.cpp
  LIBS PatchSeg::nn
)
