file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(_src ${_tests})
  get_filename_component(_name ${_src} NAME_WE)
  robopack_add_test(sim_${_name} SOURCES ${_src} DEPS robopack::sim robopack::io)
endforeach()
# The test of MuJoCo 2.2.2's box-box phantoms drives MuJoCo directly through the module's
# internal glue (src/sim/mujoco_support.hpp).
find_package(mujoco 2.2 REQUIRED)
target_link_libraries(sim_test_phantom_contacts PRIVATE mujoco::mujoco)
target_include_directories(sim_test_phantom_contacts PRIVATE ${PROJECT_SOURCE_DIR}/src/sim)
