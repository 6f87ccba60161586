# VGG16 (nn/models/): layer shapes, options, determinism, full-model gradients.
patchseg_add_test(test_nn_models SOURCES
  vgg16_test.cpp
  vgg16_gradient_test.cpp
  diffusion_net_test.cpp
  LIBS PatchSeg::nn
)
