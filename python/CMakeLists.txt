# The patchseg Python module: patchseg._patchseg (src/patchseg_module.cpp,
# nanobind) over the pipeline layer, linked statically into one extension,
# and the package around it (patchseg/). Built by `pip install .`
# (pyproject.toml), which installs the component "python" alone: the
# package, the extension, its stubs and the bundled model under
# patchseg/share/models/, where patchseg/__init__.py points the module.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT nanobind_ROOT)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT COMMAND_ERROR_IS_FATAL ANY)
endif()
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_patchseg NB_STATIC src/patchseg_module.cpp)
target_include_directories(_patchseg PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_patchseg PRIVATE PatchSeg::pipeline PatchSeg::runtime_settings)
patchseg_warnings(_patchseg)

# Typed stubs, from the built module itself.
nanobind_add_stub(_patchseg_stub MODULE _patchseg OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/_patchseg.pyi
                  PYTHON_PATH $<TARGET_FILE_DIR:_patchseg> DEPENDS _patchseg)

install(TARGETS _patchseg LIBRARY DESTINATION patchseg COMPONENT python)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_patchseg.pyi DESTINATION patchseg COMPONENT python)
install(FILES ${PROJECT_SOURCE_DIR}/models/default.psm ${PROJECT_SOURCE_DIR}/models/default.json
        DESTINATION patchseg/share/models COMPONENT python)
