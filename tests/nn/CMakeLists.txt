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
  grid_mirror_test.cpp
  determinism_test.cpp
  LIBS PatchSeg::nn
)
# The OpenBLAS kernel choice again with the user's OPENBLAS_CORETYPE set.
add_test(NAME "test_nn_layers:OpenBLAS kernels set by OPENBLAS_CORETYPE"
         COMMAND test_nn_layers "host GEMMs run the user's OpenBLAS kernels*")
set_tests_properties("test_nn_layers:OpenBLAS kernels set by OPENBLAS_CORETYPE"
                     PROPERTIES ENVIRONMENT OPENBLAS_CORETYPE=Haswell)
add_subdirectory(models)
