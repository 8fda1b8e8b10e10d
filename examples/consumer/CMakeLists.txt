# A project of its own that uses the installed glint:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=/where/glint/is/installed
cmake_minimum_required(VERSION 3.25)
project(glint_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(glint 0.2 CONFIG REQUIRED COMPONENTS core)
add_executable(render_scene render_scene.cpp)
target_link_libraries(render_scene PRIVATE glint::core)
