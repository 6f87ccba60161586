# Sources of host/cl (kernel_source.cpp belongs to the patchseg_kernels target).
target_sources(patchseg_host PRIVATE
  cl_check.cpp
  device_selection.cpp
  device_context.cpp
  program_cache.cpp
  smoke_kernel.cpp
)

# Per-device CLBlast tuning store and the reader of CLBlast's tuner output.
target_sources(patchseg_host PRIVATE clblast_tuning.cpp clblast_tuner_output.cpp)
