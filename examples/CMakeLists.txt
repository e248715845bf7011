# A program that uses the installed sspc library, built on its own:
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=<where sspc is installed>
cmake_minimum_required(VERSION 3.25)
project(sspc_example LANGUAGES CXX)

find_package(sspc 0.1 REQUIRED)

add_executable(sspc_example query_box.cpp)
target_link_libraries(sspc_example PRIVATE sspc::sspc)
