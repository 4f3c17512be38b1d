# One test executable per tests/<module>/test_*.cpp, linked with that module's libraries.
foreach(module core rules arrange io cli robot motion sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
