# Module 'serve': the packing service over HTTP (docs/serve.md), on Debian's cpp-httplib
# (compiled libcpp-httplib.so, no CMake config: pkg-config) and SQLite (job store, WAL).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

robopack_add_module(serve
  SOURCES server.cpp plan_pool.cpp routes.cpp job_store.cpp metrics.cpp requests.cpp calls.cpp jobs.cpp
  DEPS robopack::core robopack::arrange robopack::io robopack::pack nlohmann_json::nlohmann_json
  PRIVATE_DEPS PkgConfig::HTTPLIB SQLite::SQLite3 Threads::Threads)
# httplib.h instantiates libstdc++'s <regex>, in which GCC 12 at -O1 (the sanitizer build)
# reports -Wmaybe-uninitialized on std::function moves inside _NFA (a false positive in the
# system header, GCC bug 105562); the warning stays on for the rest of the project.
set(ROBOPACK_HTTPLIB_WARNING_FIX $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized> CACHE INTERNAL "")
target_compile_options(robopack_serve PRIVATE ${ROBOPACK_HTTPLIB_WARNING_FIX})
# What a consumer of the installed package needs for this module (cmake/RobopackInstall.cmake).
robopack_package_dependency(
  "find_dependency(SQLite3)"
  "find_dependency(Threads)"
  "if(NOT TARGET PkgConfig::HTTPLIB)"
  "  pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # Debian's libcpp-httplib-dev"
  "endif()")
