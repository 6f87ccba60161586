# The optimizer and the learning-rate curve (nn/optim/).
patchseg_add_test(test_nn_optim SOURCES
  sgd_test.cpp
  adam_test.cpp
  learning_rate_schedule_test.cpp
  LIBS PatchSeg::nn
)
