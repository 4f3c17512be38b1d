# A program of your own against the installed robopack package (docs/build.md):
#   cmake --install build --prefix P
#   cmake -S examples/api -B build-api -DCMAKE_PREFIX_PATH=P && cmake --build build-api
#   build-api/robopack_api_example examples/paper/order.json
cmake_minimum_required(VERSION 3.25)
project(robopack_api_example LANGUAGES CXX)

find_package(robopack 0.1 REQUIRED)

add_executable(robopack_api_example main.cpp)
target_compile_features(robopack_api_example PRIVATE cxx_std_20)
target_link_libraries(robopack_api_example PRIVATE robopack::robopack)
