# The installable package (docs/build.md). `cmake --install build --prefix P` puts under P:
#   lib/librobopack_<module>.a        every module robopack_add_module() creates
#   include/robopack/...              the whole public include tree
#   lib/cmake/robopack/               robopackConfig.cmake, its version file, the exported targets
#                                     robopack::<module>, robopack::robopack (all modules)
#   bin/robopack                      the CLI
#   share/robopack/data/              the bundled data (robots/, cells/), found at run time by
#                                     io::data_dir() relative to the binary (no path built in)
#   share/robopack/schemas/           the JSON Schemas of the file formats (docs/formats.md)
#   share/doc/robopack/LICENSE
# The install rules run at the end of the top-level CMakeLists.txt (cmake_language(DEFER)), so a
# module added anywhere is installed and joins the umbrella target without an edit here.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ROBOPACK_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/robopack)
# Fixed: io::data_dir() looks for share/robopack/data next to the binary and its parents.
set(ROBOPACK_INSTALL_DATADIR share/robopack/data)

# The build folder gets the same relative layout: <build>/share/robopack/data links to the
# source tree's data/, so the CLI, the tests and the benchmarks of a build folder find it.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/robopack)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/data ${PROJECT_BINARY_DIR}/${ROBOPACK_INSTALL_DATADIR}
     SYMBOLIC COPY_ON_ERROR)

# robopack_package_dependency(<cmake line>...): a line robopackConfig.cmake runs before it
# imports the targets, for a third-party dependency a module adds (e.g.
# "find_dependency(SQLite3)"). The dependencies of today's modules are in robopackConfig.cmake.in.
function(robopack_package_dependency)
  set_property(GLOBAL APPEND PROPERTY ROBOPACK_CONFIG_DEPENDENCIES ${ARGN})
endfunction()

function(_robopack_install_package)
  get_property(modules GLOBAL PROPERTY ROBOPACK_MODULES)
  set(targets "")
  foreach(m IN LISTS modules)
    list(APPEND targets robopack_${m})
  endforeach()

  # The umbrella: every module (named robopack_package: the executable is 'robopack').
  add_library(robopack_package INTERFACE)
  add_library(robopack::robopack ALIAS robopack_package)
  target_link_libraries(robopack_package INTERFACE ${targets})
  set_target_properties(robopack_package PROPERTIES EXPORT_NAME robopack)
  # The modules link the warning/sanitizer set privately; exported, a consumer gets only its
  # link options (the sanitizer runtime of a sanitizer build), never its compile options.
  set_target_properties(robopack_options PROPERTIES EXPORT_NAME options)
  get_target_property(flags robopack_options INTERFACE_COMPILE_OPTIONS)
  if(flags)
    set(build_only "")
    foreach(flag IN LISTS flags)
      list(APPEND build_only "$<BUILD_INTERFACE:${flag}>")
    endforeach()
    set_property(TARGET robopack_options PROPERTY INTERFACE_COMPILE_OPTIONS "${build_only}")
  endif()

  install(TARGETS ${targets} robopack_package robopack_options EXPORT robopackTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/robopack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS robopack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${ROBOPACK_INSTALL_DATADIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/schemas/ DESTINATION share/robopack/schemas)
  install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})

  install(EXPORT robopackTargets NAMESPACE robopack:: DESTINATION ${ROBOPACK_INSTALL_CMAKEDIR})
  get_property(extra GLOBAL PROPERTY ROBOPACK_CONFIG_DEPENDENCIES)
  list(JOIN extra "\n" ROBOPACK_CONFIG_DEPENDENCIES)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/robopackConfig.cmake.in
    ${PROJECT_BINARY_DIR}/robopackConfig.cmake
    INSTALL_DESTINATION ${ROBOPACK_INSTALL_CMAKEDIR}
    PATH_VARS ROBOPACK_INSTALL_DATADIR)
  # 0.x: a minor version may change the API.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/robopackConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/robopackConfig.cmake ${PROJECT_BINARY_DIR}/robopackConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/cmake/RobopackOmpl.cmake
          DESTINATION ${ROBOPACK_INSTALL_CMAKEDIR})
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _robopack_install_package)
