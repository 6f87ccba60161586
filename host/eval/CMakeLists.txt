# host/eval: class-prior adaptation, probability smoothing, the face vote, the part graph, the accuracy metric.
patchseg_host_module(eval
  SOURCES
    class_prior_adaptation.cpp
    face_vote.cpp
    segmentation_score.cpp
    prediction_file.cpp
    probability_smoothing.cpp
    face_neighbours.cpp
    part_graph.cpp
  LINK PUBLIC PatchSeg::host_dataset PRIVATE PkgConfig::PATCHSEG_MAXFLOW)
