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
)
target_link_libraries(patchseg PRIVATE PatchSeg::pipeline CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_include_directories(patchseg PRIVATE ${PROJECT_SOURCE_DIR})
patchseg_warnings(patchseg)
