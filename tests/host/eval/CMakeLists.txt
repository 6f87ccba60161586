patchseg_add_test(test_eval SOURCES
  class_prior_adaptation_test.cpp
  face_vote_test.cpp
  segmentation_score_test.cpp
  prediction_file_test.cpp
  probability_smoothing_test.cpp
  part_graph_test.cpp
)
