# Benchmarks: Google Benchmark executables, one per bench_*.cpp. Run them by hand; they
# print figures and are not part of the test suite.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(_src ${_benches})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE robopack::io benchmark::benchmark robopack::options)
  target_compile_definitions(${_name} PRIVATE ROBOPACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${_name} PRIVATE $<TARGET_NAME_IF_EXISTS:robopack_robot> $<TARGET_NAME_IF_EXISTS:robopack_motion> $<TARGET_NAME_IF_EXISTS:robopack_io_motion>
                        $<TARGET_NAME_IF_EXISTS:robopack_pack>)
endforeach()
