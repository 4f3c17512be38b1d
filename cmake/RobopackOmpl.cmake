# robopack_ompl: an imported target for OMPL, which ships none (its config gives variables only,
# /work/shared/DEPENDENCIES.md). Used by src/motion/CMakeLists.txt and, installed, by
# robopackConfig.cmake, so the build and a package consumer link the same way. Expects
# find_package(ompl) (or find_dependency) to have run.
#
# OMPL_LIBRARIES also names Boost's unversioned .so files, which exist only with the Boost -dev
# packages OMPL does not pull in; libompl.so already depends on the versioned ones. Its
# pkg-config file is not used: it adds -std=c++14.
if(NOT TARGET robopack_ompl)
  find_library(ROBOPACK_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
  add_library(robopack_ompl UNKNOWN IMPORTED)
  set_target_properties(robopack_ompl PROPERTIES
    IMPORTED_LOCATION "${ROBOPACK_OMPL_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}")
endif()
