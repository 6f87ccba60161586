target_sources(patchseg_host PRIVATE
  atomic_file.cpp
  progress_meter.cpp
)
