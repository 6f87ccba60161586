# host/cl: the OpenCL runtime: device choice, contexts, the program cache (kernel_source.cpp belongs
# to the patchseg_kernels target), the CLBlast tuning store and the reader of its tuners' output.
patchseg_host_module(cl
  SOURCES
    cl_check.cpp
    device_selection.cpp
    device_context.cpp
    program_cache.cpp
    build_diagnostics.cpp
    smoke_kernel.cpp
    clblast_tuning.cpp
    clblast_tuner_output.cpp
  LINK PUBLIC PatchSeg::host_core PatchSeg::OpenCL clblast PRIVATE PatchSeg::kernels nlohmann_json::nlohmann_json)
