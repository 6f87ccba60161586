# The pipeline layer, above host/ and nn/: a mesh's inputs to the network,
# the preprocess cache, the sample source that rasterizes cached grids,
# segmentation of a mesh, and what a model reads.
add_library(patchseg_pipeline STATIC)
add_library(PatchSeg::pipeline ALIAS patchseg_pipeline)
target_include_directories(patchseg_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(patchseg_pipeline PUBLIC PatchSeg::host PatchSeg::nn
                      PRIVATE nlohmann_json::nlohmann_json)
patchseg_warnings(patchseg_pipeline)
target_sources(patchseg_pipeline PRIVATE
  body_mesh.cpp
  mesh_inputs.cpp
  preprocess_cache.cpp
  model_inputs.cpp
  cache_sample_source.cpp
  segmenter.cpp
  mesh_features.cpp
  mesh_geodesic.cpp
  training_run.cpp
  preprocess_dataset.cpp
  evaluation.cpp
  dataset_report.cpp
  segmentation_files.cpp
  segment_batch.cpp
  dataset_copies.cpp
  patch_figure.cpp
  mesh_report.cpp
  result_page.cpp
  refiner_inputs.cpp
  refiner.cpp
  refiner_training.cpp
)
# The result page's HTML template (result_page.hpp).
patchseg_embed_files(TARGET patchseg_pipeline BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR} FILES result_page.html
                     HEADER pipeline/page_templates.hpp NAMESPACE patchseg::pipeline FUNCTION page_templates)
