# patchseg_embed_kernels(TARGET <lib> BASE_DIR <dir> FILES <a.cl> ...)
#
# Turns each OpenCL C file into a string in a generated C++ source compiled
# into <lib>, looked up at run time by its path relative to BASE_DIR (for
# example "raster/raster_grid.cl") through patchseg::cl::embedded_kernel_source.
# With PATCHSEG_KERNELS_FROM_DISK the runtime reads BASE_DIR instead, so a
# kernel edit needs no rebuild.
function(patchseg_embed_kernels)
  cmake_parse_arguments(ARG "" "TARGET;BASE_DIR" "FILES" ${ARGN})
  set(generated ${CMAKE_CURRENT_BINARY_DIR}/embedded_kernels.cpp)
  set(inputs)
  foreach(file IN LISTS ARG_FILES)
    list(APPEND inputs ${ARG_BASE_DIR}/${file})
  endforeach()
  add_custom_command(
    OUTPUT ${generated}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${generated} -DBASE_DIR=${ARG_BASE_DIR}
            "-DFILES=${ARG_FILES}" -P ${PROJECT_SOURCE_DIR}/cmake/PatchSegWriteKernels.cmake
    DEPENDS ${inputs} ${PROJECT_SOURCE_DIR}/cmake/PatchSegWriteKernels.cmake
    COMMENT "Embedding OpenCL kernels"
    VERBATIM)
  target_sources(${ARG_TARGET} PRIVATE ${generated})
  if(PATCHSEG_KERNELS_FROM_DISK)
    target_compile_definitions(${ARG_TARGET} PRIVATE PATCHSEG_KERNEL_DIR="${ARG_BASE_DIR}")
  endif()
endfunction()
