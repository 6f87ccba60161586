patchseg_add_test(test_pipeline SOURCES
  body_mesh_test.cpp
  mesh_inputs_test.cpp
  preprocess_cache_test.cpp
  mirror_inputs_test.cpp
  cache_sample_source_test.cpp
  model_inputs_test.cpp
  segmenter_test.cpp
  dataset_copies_test.cpp
  result_page_test.cpp
  mesh_features_test.cpp
  mesh_geodesic_test.cpp
  training_run_test.cpp
  segment_batch_test.cpp
  refiner_training_test.cpp
  LIBS PatchSeg::pipeline nlohmann_json::nlohmann_json
)
