# Module 'sim': the physics check in MuJoCo and headless pictures (issue 4).
# MuJoCo 2.2.2's CMake target names a qhull include folder: needs libqhull-dev.
find_package(mujoco 2.2 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)  # Debian's compiled libstb.so

robopack_add_module(sim
  SOURCES options.cpp scene.cpp verify.cpp screen.cpp mujoco_support.cpp renderer.cpp
  DEPS robopack::core robopack::arrange
  PRIVATE_DEPS mujoco::mujoco OpenGL::EGL PkgConfig::STB)
include(${CMAKE_CURRENT_SOURCE_DIR}/execute.cmake)
