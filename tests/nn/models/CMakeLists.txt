# VGG16 (nn/models/): layer shapes, options, determinism, full-model gradients.
patchseg_add_test(test_nn_models SOURCES
  vgg16_test.cpp
  vgg16_gradient_test.cpp
  LIBS PatchSeg::nn
)

# The training core beside the model (nn/checkpoint, nn/trainer, nn/predict,
# nn/optim/learning_rate_schedule); the test files sit in tests/nn/, mirroring
# nn/.
patchseg_add_test(test_nn_training SOURCES
  ../learning_rate_schedule_test.cpp
  ../checkpoint_test.cpp
  ../predict_test.cpp
  ../trainer_test.cpp
  LIBS PatchSeg::nn
)
