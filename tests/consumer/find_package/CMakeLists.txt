# Consumer of an installed alhazen through its CMake package (tests/consumer/run.sh).
cmake_minimum_required(VERSION 3.16)
project(alhazen_consumer LANGUAGES CXX)
find_package(alhazen 0.1 REQUIRED)
add_executable(consumer ../consumer.cpp)
# No CMAKE_CXX_STANDARD here: C++17 comes from alhazen::alhazen (cxx_std_17).
target_link_libraries(consumer PRIVATE alhazen::alhazen)
