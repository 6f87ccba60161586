target_sources(patchseg_host PRIVATE
  mesh_inputs.cpp
  preprocess_cache.cpp
)
