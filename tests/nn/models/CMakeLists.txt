# VGG16 and ResNet50 (nn/models/): layer shapes, options, determinism, full-model gradients.
patchseg_add_test(test_nn_models SOURCES
  vgg16_test.cpp
  vgg16_gradient_test.cpp
  diffusion_net_test.cpp
  resnet50_test.cpp
  resnet50_gradient_test.cpp
  network_test.cpp
  LIBS PatchSeg::nn
)
