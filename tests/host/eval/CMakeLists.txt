patchseg_add_test(test_eval SOURCES
  face_vote_test.cpp
  segmentation_score_test.cpp
  prediction_file_test.cpp
  probability_smoothing_test.cpp
)
