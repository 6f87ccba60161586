# Sources of host/eval.
target_sources(patchseg_host PRIVATE
  face_vote.cpp
  segmentation_score.cpp
  prediction_file.cpp
  probability_smoothing.cpp
)
