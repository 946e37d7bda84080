# A program of its own built against an installed rheoband:
#   cmake --install build/release --prefix PREFIX
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build/consumer && build/consumer/rheoband_consumer
cmake_minimum_required(VERSION 3.22)
project(rheoband_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(rheoband 0.1 CONFIG REQUIRED)
add_executable(rheoband_consumer main.cpp)
target_link_libraries(rheoband_consumer PRIVATE rheoband::particle rheoband::continuum)
