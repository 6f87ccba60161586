target_sources(patchseg_host PRIVATE
  atomic_file.cpp
)
