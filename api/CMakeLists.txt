# libpatchseg: the public C++ API (include/patchseg/patchseg.hpp), a shared
# library that links every layer below it privately (their symbols hidden), so
# a program using it needs the one header and no other package's.
add_library(patchseg_api SHARED patchseg.cpp)
add_library(PatchSeg::patchseg ALIAS patchseg_api)
# The bundled model, from the library's folder: the install's layout, which
# the build tree repeats (the library in ${CMAKE_INSTALL_LIBDIR}, the data in
# share/patchseg, tools/CMakeLists.txt).
file(RELATIVE_PATH data_from_library ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_PREFIX}/share/patchseg)
set_target_properties(patchseg_api PROPERTIES
  OUTPUT_NAME patchseg
  EXPORT_NAME patchseg
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
target_include_directories(patchseg_api PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(patchseg_api INTERFACE cxx_std_17)
target_compile_definitions(patchseg_api PRIVATE PATCHSEG_API_BUILD PATCHSEG_DATA_FROM_LIBRARY="${data_from_library}")
target_link_libraries(patchseg_api PRIVATE PatchSeg::pipeline PatchSeg::runtime_settings)
# The static libraries' symbols stay inside: only the API is exported.
target_link_options(patchseg_api PRIVATE -Wl,--exclude-libs,ALL)
patchseg_warnings(patchseg_api)
add_dependencies(patchseg_api patchseg_bundled_models)

install(TARGETS patchseg_api EXPORT PatchSegTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/include/patchseg/patchseg.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/patchseg)

# find_package(PatchSeg CONFIG) -> PatchSeg::patchseg.
set(package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/PatchSeg)
install(EXPORT PatchSegTargets NAMESPACE PatchSeg:: DESTINATION ${package_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/PatchSegConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/PatchSegConfig.cmake INSTALL_DESTINATION ${package_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/PatchSegConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/PatchSegConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/PatchSegConfigVersion.cmake
        DESTINATION ${package_dir})
