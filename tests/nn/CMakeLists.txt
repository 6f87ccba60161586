# nn/ itself: tensors, GEMMs, the grid mirror, checkpoints, inference, the
# trainer, and bit-reproducible training; the layers, the optimizer and the
# model have folders of their own, mirroring nn/.
patchseg_add_test(test_nn SOURCES
  tensor_test.cpp
  gemm_test.cpp
  grid_mirror_test.cpp
  determinism_test.cpp
  checkpoint_test.cpp
  predict_test.cpp
  trainer_test.cpp
  gradient_buckets_test.cpp
  LIBS PatchSeg::nn
)
# The OpenBLAS kernel choice again with the user's OPENBLAS_CORETYPE set.
add_test(NAME "test_nn:OpenBLAS kernels set by OPENBLAS_CORETYPE"
         COMMAND test_nn "host GEMMs run the user's OpenBLAS kernels*")
set_tests_properties("test_nn:OpenBLAS kernels set by OPENBLAS_CORETYPE"
                     PROPERTIES ENVIRONMENT OPENBLAS_CORETYPE=Haswell)
add_subdirectory(layers)
add_subdirectory(optim)
add_subdirectory(models)
