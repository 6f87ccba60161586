patchseg_add_test(test_pipeline SOURCES
  preprocess_cache_test.cpp
  mirror_inputs_test.cpp
  cache_sample_source_test.cpp
  model_inputs_test.cpp
  mesh_inputs_test.cpp
  LIBS PatchSeg::pipeline
)
