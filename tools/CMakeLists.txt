# The environment's settings, read once by every entry point: the patchseg
# command line, the tests' and the benchmarks' mains (runtime_settings.hpp).
add_library(patchseg_runtime_settings STATIC runtime_settings.cpp)
add_library(PatchSeg::runtime_settings ALIAS patchseg_runtime_settings)
target_include_directories(patchseg_runtime_settings PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(patchseg_runtime_settings PUBLIC PatchSeg::host PatchSeg::nn)
patchseg_warnings(patchseg_runtime_settings)

# The bundled model, where the executables look for it: share/patchseg/ beside
# the folder of the executable (host/core/bundled_data.hpp), here
# ${CMAKE_BINARY_DIR}/share/patchseg/models/ for build/tools/patchseg.
set(PATCHSEG_BUNDLED_DATA_DIR ${CMAKE_BINARY_DIR}/share/patchseg CACHE INTERNAL
    "Where the build puts the files the executables find beside them")
set(bundled_models)
foreach(file default.psm default.json)
  add_custom_command(OUTPUT ${PATCHSEG_BUNDLED_DATA_DIR}/models/${file}
                     COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/models/${file}
                             ${PATCHSEG_BUNDLED_DATA_DIR}/models/${file}
                     DEPENDS ${PROJECT_SOURCE_DIR}/models/${file}
                     COMMENT "Bundling models/${file}")
  list(APPEND bundled_models ${PATCHSEG_BUNDLED_DATA_DIR}/models/${file})
endforeach()
add_custom_target(patchseg_bundled_models ALL DEPENDS ${bundled_models})
install(FILES ${bundled_models} DESTINATION share/patchseg/models)

if(NOT PATCHSEG_BUILD_TOOLS)
  return()
endif()

# The patchseg command line: one file per subcommand under commands/, each a
# thin layer over host/ and nn/.
add_executable(patchseg
  patchseg.cpp
  commands/info_command.cpp
  commands/mannequin_command.cpp
  commands/preprocess_command.cpp
  commands/geodesic_command.cpp
  commands/patch_command.cpp
  commands/dataset_command.cpp
  commands/evaluate_command.cpp
  commands/devices_command.cpp
  commands/tune_command.cpp
  commands/features_command.cpp
  commands/train_command.cpp
  commands/segment_command.cpp
  commands/subdivide_command.cpp
  commands/report_command.cpp
  commands/refine_command.cpp
)
target_link_libraries(patchseg PRIVATE PatchSeg::pipeline PatchSeg::runtime_settings CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_include_directories(patchseg PRIVATE ${PROJECT_SOURCE_DIR})
patchseg_warnings(patchseg)
if(PATCHSEG_WITH_MPI)
  target_link_libraries(patchseg PRIVATE PatchSeg::nn_mpi)
endif()
add_dependencies(patchseg patchseg_bundled_models)
install(TARGETS patchseg RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
