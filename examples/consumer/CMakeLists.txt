# A robot codebase that uses an installed libdomo: this is all it takes.
cmake_minimum_required(VERSION 3.22)
project(domo_consumer LANGUAGES CXX)
find_package(domo REQUIRED)
add_executable(domo_consumer main.cpp)
target_link_libraries(domo_consumer PRIVATE domo::domo)
# libdomo finds its own data (domo::dataDirectory(): share/domo beside the installed library);
# domo_DATA_DIR (set by domoConfig.cmake) is that directory for CMake code that needs it.
