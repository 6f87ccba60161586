# Sources of host/eval.
target_sources(patchseg_host PRIVATE
  class_prior_adaptation.cpp
  face_vote.cpp
  segmentation_score.cpp
  prediction_file.cpp
  probability_smoothing.cpp
)
