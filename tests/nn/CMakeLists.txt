patchseg_add_test(test_nn_layers SOURCES
  tensor_test.cpp
  gemm_test.cpp
  conv3x3_test.cpp
  relu_test.cpp
  max_pool2x2_test.cpp
  linear_test.cpp
  batch_norm2d_test.cpp
  softmax_cross_entropy_test.cpp
  sgd_test.cpp
  dropout_test.cpp
  determinism_test.cpp
  LIBS PatchSeg::nn
)
add_subdirectory(models)
