# The settings every entry point reads from the environment (tools/runtime_settings.hpp).
patchseg_add_test(test_tools SOURCES runtime_settings_test.cpp LIBS PatchSeg::runtime_settings)

# The command line end to end: exit codes and messages on good and bad input.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh)
set(meshes ${PROJECT_SOURCE_DIR}/tests/data/mesh)
set(datasets ${PROJECT_SOURCE_DIR}/tests/data/datasets)

# patchseg_cli_test(<name> <exit code> <output regex> <patchseg arguments>...)
function(patchseg_cli_test name code pattern)
  add_test(NAME cli:${name} COMMAND ${expect} ${code} ${pattern} $<TARGET_FILE:patchseg> ${ARGN})
endfunction()

# Every malformed mesh file: exit 3 with the file's name in the message.
foreach(file empty_file.obj no_faces.obj nan_coordinate.obj inf_coordinate.off index_out_of_range.obj
             negative_index.obj huge_counts.off truncated.off truncated_faces.off broken_header.ply
             unknown_format.xyz coincident_points.obj collinear_points.obj)
  patchseg_cli_test(info_rejects_${file} 3 "error: .*${file}" info ${meshes}/${file})
  # segment reads the mesh before the model, so the mesh's error is the one reported.
  patchseg_cli_test(segment_rejects_${file} 3 "error: .*${file}" segment ${meshes}/${file}
                    -o ${CMAKE_CURRENT_BINARY_DIR}/never_segmented.ply)
  patchseg_cli_test(features_rejects_${file} 3 "error: .*${file}" features ${meshes}/${file}
                    --out ${CMAKE_CURRENT_BINARY_DIR}/never_written.npy)
endforeach()
patchseg_cli_test(info_missing_file 3 "no such file" info ${meshes}/does_not_exist.obj)
# Repairs and warnings are reported, and the command succeeds.
patchseg_cli_test(info_reports_inverted 0 "repaired: inverted orientation" info ${meshes}/inverted.obj)
patchseg_cli_test(info_reports_non_manifold_edge 0 "non-manifold edges" info ${meshes}/non_manifold_edge.obj)
patchseg_cli_test(info_json 0 "\"euler_characteristic\": 2" info --json ${meshes}/tetrahedron.ply)
patchseg_cli_test(bad_usage 2 "info" info)
patchseg_cli_test(geodesic_bad_source 2 "--source 9 is not a vertex of" geodesic ${meshes}/tetrahedron.obj --source 9
                  --out ${CMAKE_CURRENT_BINARY_DIR}/never_written.txt)
patchseg_cli_test(features_bad_set 2 "unknown letter .X." features ${meshes}/tetrahedron.obj --set WXA
                  --out ${CMAKE_CURRENT_BINARY_DIR}/never_written.npy)
# features of a mesh with a vertex in no face: the body's, a NaN row for the vertex.
patchseg_cli_test(features_of_the_body 0 "1 vertex in no face left without descriptors \\(NaN rows\\)"
                  features ${meshes}/isolated_vertex.obj --out ${CMAKE_CURRENT_BINARY_DIR}/isolated_vertex.npy)
patchseg_cli_test(devices_unknown 4 "nosuch" devices --device nosuch)

# Datasets: consistent fixtures pass, every malformed one names its bad file.
foreach(layout meshcnn maron generic)
  patchseg_cli_test(dataset_${layout} 0 "problems none" dataset ${datasets}/${layout})
endforeach()
patchseg_cli_test(dataset_meshcnn_malformed 3 "d.eseg: 5 edge labels" dataset ${datasets}/meshcnn_malformed)
patchseg_cli_test(dataset_maron_malformed 3 "scape_corrected.txt: 7 face labels" dataset ${datasets}/maron_malformed)
patchseg_cli_test(dataset_generic_malformed 3 "wrong_count.txt: 5 labels" dataset ${datasets}/generic_malformed)
patchseg_cli_test(dataset_generic_ambiguous 3 "--labels face or --labels vertex" dataset ${datasets}/generic_ambiguous)

# Preprocess a fixture dataset, then again: the second run keeps every entry.
set(cache ${CMAKE_CURRENT_BINARY_DIR}/preprocess_cache)
add_test(NAME cli:preprocess_fresh COMMAND ${CMAKE_COMMAND} -E rm -rf ${cache})
patchseg_cli_test(preprocess_makes 0 "preprocessed 4 meshes, kept 0" preprocess --dataset ${datasets}/meshcnn
                  --out ${cache} --m 4 --resolution 8)
patchseg_cli_test(preprocess_resumes 0 "preprocessed 0 meshes, kept 4" preprocess --dataset ${datasets}/meshcnn
                  --out ${cache} --m 4 --resolution 8)
patchseg_cli_test(preprocess_remakes_on_new_options 0 "preprocessed 4 meshes, kept 0" preprocess
                  --dataset ${datasets}/meshcnn --out ${cache} --m 3 --resolution 8)
set_tests_properties(cli:preprocess_fresh PROPERTIES FIXTURES_SETUP preprocess_cache)
set_tests_properties(cli:preprocess_makes PROPERTIES FIXTURES_REQUIRED preprocess_cache DEPENDS cli:preprocess_fresh)
set_tests_properties(cli:preprocess_resumes PROPERTIES DEPENDS cli:preprocess_makes)
set_tests_properties(cli:preprocess_remakes_on_new_options PROPERTIES DEPENDS cli:preprocess_resumes)
patchseg_cli_test(preprocess_bad_features 2 "unknown letter .X." preprocess --dataset ${datasets}/meshcnn
                  --out ${CMAKE_CURRENT_BINARY_DIR}/never_made --features WXA)

# The product end to end on generated mannequins: preprocess, train (learning,
# bit-identical resume), segment (outputs, chunking), evaluate --model, bad input.
add_test(NAME cli:train_segment_end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/train_segment_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/train_segment)
# Under the sanitizers without leak checking: LeakSanitizer's tracer crashes
# while it stops the threads at the exit of nearly every segment of this suite
# (google/sanitizers#1353, with one PoCL worker too), which hides the command's
# outcome; the other suites and the Catch2 tests keep checking for leaks.
if(PATCHSEG_SANITIZE)
  set_tests_properties(cli:train_segment_end_to_end PROPERTIES ENVIRONMENT
                       "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:strict_string_checks=1")
endif()

# The global refinement: segment --probabilities, refine train (the loss falls,
# resume), segment and evaluate --refiner (with --part-graph), bad input.
add_test(NAME cli:refine
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/refine_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/refine)
set_tests_properties(cli:refine PROPERTIES LABELS "cli;refine")
if(PATCHSEG_SANITIZE)  # segment's LeakSanitizer tracer crash, as for cli:train_segment_end_to_end
  set_tests_properties(cli:refine PROPERTIES ENVIRONMENT
                       "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:strict_string_checks=1")
endif()

# The bundled model beside the executable: found from any working directory,
# a copy without share/ fails naming the path, PATCHSEG_MODEL overrides it.
add_test(NAME cli:bundled_model
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bundled_model_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/bundled_model)
# The bundled model's accuracy on the benchmark's test meshes holds the figure
# docs/RESULTS.md reports (within 0.3 point); skipped only without the data.
# Instrumented builds leave it out: 18 meshes segmented under the sanitizers
# take minutes and test no code the plain build does not.
if(NOT PATCHSEG_SANITIZE AND NOT PATCHSEG_FUZZ)
  add_test(NAME cli:bundled_model_accuracy
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bundled_accuracy_test.sh $<TARGET_FILE:patchseg>
                   ${PROJECT_SOURCE_DIR}/models/default.psm
                   ${PROJECT_SOURCE_DIR}/../shared/data/human_seg ${PROJECT_SOURCE_DIR}/docs/RESULTS.md)
  set_tests_properties(cli:bundled_model_accuracy PROPERTIES SKIP_RETURN_CODE 77)
endif()
# The GPU path (--device-path gpu) beside the device's own: the test meshes'
# face labels and one training epoch's loss (tests/tools/gpu_path_test.sh);
# the plain build only, like the accuracy above.
if(NOT PATCHSEG_SANITIZE AND NOT PATCHSEG_FUZZ)
  add_test(NAME gpu_path:segment_test_meshes
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gpu_path_test.sh segment $<TARGET_FILE:patchseg>
                   ${CMAKE_CURRENT_BINARY_DIR}/gpu_path_segment ${PROJECT_SOURCE_DIR}/../shared/data/human_seg)
  add_test(NAME gpu_path:train_epoch
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gpu_path_test.sh train $<TARGET_FILE:patchseg>
                   ${CMAKE_CURRENT_BINARY_DIR}/gpu_path_train)
  set_tests_properties(gpu_path:segment_test_meshes gpu_path:train_epoch PROPERTIES LABELS gpu_path
                       SKIP_RETURN_CODE 77)
  # scripts/gpu_check.sh --dry-run on this machine's device (under 2 minutes).
  add_test(NAME gpu_check:dry_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gpu_check_test.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/gpu_check_dry_run)
  set_tests_properties(gpu_check:dry_run PROPERTIES LABELS gpu_path TIMEOUT 300)
endif()
# An unknown --device-path fails naming the option, before or after the verb.
patchseg_cli_test(unknown_device_path 2 "--device-path cpu: unknown device path" --device-path cpu info
                  ${meshes}/tetrahedron.obj)
patchseg_cli_test(unknown_gemm_option 2 "--gemm cublas: unknown GEMM backend" info ${meshes}/tetrahedron.obj
                  --gemm cublas)
# An unknown PATCHSEG_GEMM or PATCHSEG_CONV fails naming the variable.
add_test(NAME cli:unknown_gemm_backend
         COMMAND ${CMAKE_COMMAND} -E env PATCHSEG_GEMM=cublas
                 ${expect} 2 "PATCHSEG_GEMM=cublas: unknown GEMM backend" $<TARGET_FILE:patchseg> info ${meshes}/tetrahedron.obj)
add_test(NAME cli:unknown_conv_algorithm
         COMMAND ${CMAKE_COMMAND} -E env PATCHSEG_CONV=fft
                 ${expect} 2 "PATCHSEG_CONV=fft: unknown convolution algorithm" $<TARGET_FILE:patchseg> info ${meshes}/tetrahedron.obj)

# Every malformed input (meshes, label and prediction files, models,
# checkpoints, caches) through every command that reads it: exit 3 naming the
# file, no output; hostile but well-formed meshes segmented with a warning.
add_test(NAME cli:malformed_inputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/malformed_inputs_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/malformed_inputs)

# Broken, hostile and odd inputs and option values, each with its exit code
# (2 usage, 3 input, never 1) and a message naming the file or option in plain
# words, with no library message or unprintable byte in any output; odd but
# well-formed meshes segmented.
add_test(NAME cli:error_messages
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/error_messages_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/error_messages)

# Ten SIGKILLs at random moments into preprocess and into train, each resumed:
# the finished cache and run equal uninterrupted ones byte for byte.
add_test(NAME cli:kill_and_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/kill_resume)

# Raw scans: debris, stray points and any unit of length segmented with one
# warning and the clean figure's labels, meshes without a body refused
# (the largest inputs in the plain build only).
if(PATCHSEG_SANITIZE)
  set(scan_sizes small)
else()
  set(scan_sizes all)
endif()
add_test(NAME cli:scan_repair
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scan_repair_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/scan_repair ${scan_sizes})

# The result page (patchseg report, segment --html) in headless Chromium:
# drawn without an error, every part in its legend colour, bad input refused.
add_test(NAME cli:result_page
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/result_page_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/result_page)
# segment over files and folders with --out-dir: past a malformed mesh (exit 3
# at the end), summary.json, evaluate --pred-kind face on its files, output
# folders made, compiler diagnostics in the build log (shown with --verbose).
add_test(NAME cli:segment_batch
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/segment_batch_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/segment_batch)
# The install, examples/ built against it as a user's project, both programs
# run with the source and build trees hidden, and the .deb (as root).
# Instrumented builds are left out: the example would need the sanitizers' runtime.
if(PATCHSEG_BUILD_API AND NOT PATCHSEG_SANITIZE AND NOT PATCHSEG_FUZZ)
  add_test(NAME cli:install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(cli:install PROPERTIES RESOURCE_LOCK system_packages)
endif()
# segment --timings and preprocess --timings: a line per stage within the
# total, and the same outputs as an untimed run.
add_test(NAME cli:stage_timings
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stage_timings_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/stage_timings)
set_tests_properties(cli:stage_timings PROPERTIES LABELS "timings")
# segment --raster device: the grid cells on the device give the outputs of
# --raster host, timed as raster; an unknown value is a usage error.
add_test(NAME cli:raster_option
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/raster_option_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/raster_option)
set_tests_properties(cli:raster_option PROPERTIES LABELS "cli;raster")

# preprocess --shard K/N (and by rank under mpirun): the shards' cache equals
# one process's byte for byte, finished entries kept, bad shards refused.
find_program(PATCHSEG_MPIRUN NAMES mpirun mpiexec)
add_test(NAME cli:preprocess_shards
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/preprocess_shards_test.sh $<TARGET_FILE:patchseg>
                 ${CMAKE_CURRENT_BINARY_DIR}/preprocess_shards $<$<BOOL:${PATCHSEG_MPIRUN}>:${PATCHSEG_MPIRUN}>)
set_tests_properties(cli:preprocess_shards PROPERTIES LABELS "preprocess;scale_out")

# Data-parallel training under mpirun (2 ranks): the arithmetic of one
# process, and kill and resume bit for bit at 2 ranks.
if(PATCHSEG_WITH_MPI AND PATCHSEG_MPIRUN)
  add_executable(checkpoint_difference checkpoint_difference.cpp)
  target_link_libraries(checkpoint_difference PRIVATE PatchSeg::nn)
  target_include_directories(checkpoint_difference PRIVATE ${PROJECT_SOURCE_DIR})
  patchseg_warnings(checkpoint_difference)
  add_test(NAME cli:mpi_train
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_train_test.sh $<TARGET_FILE:patchseg>
                   $<TARGET_FILE:checkpoint_difference> ${CMAKE_CURRENT_BINARY_DIR}/mpi_train ${PATCHSEG_MPIRUN})
  set_tests_properties(cli:mpi_train PROPERTIES LABELS "mpi;scale_out")
  if(PATCHSEG_SANITIZE)  # the ranks' LeakSanitizer tracer crash, as for cli:train_segment_end_to_end
    set_tests_properties(cli:mpi_train PROPERTIES ENVIRONMENT
                         "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:strict_string_checks=1")
  endif()
endif()
