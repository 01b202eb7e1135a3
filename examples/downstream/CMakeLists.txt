# A project that uses an installed rlfj (docs/library.md):
#   cmake -S examples/downstream -B build-ds -DCMAKE_PREFIX_PATH=<rlfj prefix>
#   cmake --build build-ds && build-ds/downstream
# rlfj_add_robot runs `rlfj codegen` on robots/downstream2.yaml at build time
# and compiles the robot into the program, registered by name.
cmake_minimum_required(VERSION 3.25)
project(rlfj_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(rlfj 0.1 REQUIRED)

add_executable(downstream main.cc)
target_compile_options(downstream PRIVATE -Wall -Wextra -Werror)
target_link_libraries(downstream PRIVATE rlfj::sim)
rlfj_add_robot(downstream robots/downstream2.yaml)
