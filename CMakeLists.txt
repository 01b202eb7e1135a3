cmake_minimum_required(VERSION 3.25)
project(rlfj VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(RLFJ_WERROR "Treat warnings as errors" ON)
option(RLFJ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RLFJ_BUILD_TESTS "Build the GoogleTest suites" ON)
option(RLFJ_BUILD_BENCH "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra)
# GCC 12 reports a false -Wrestrict inside libstdc++'s std::string at -O3 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(RLFJ_WERROR)
  add_compile_options(-Werror)
endif()
if(RLFJ_SANITIZE)
  # The sanitizers' instrumentation makes GCC 12 report -Wmaybe-uninitialized
  # inside libstdc++ (std::regex, std::function) that -O2 alone does not.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
  # Eigen chooses its heap scheme by a macro: with glibc on LP64 it relies on
  # malloc's 16-byte alignment (EIGEN_MALLOC_ALREADY_ALIGNED 1: plain malloc and
  # free), but not when __SANITIZE_ADDRESS__ is defined (then it over-allocates
  # and frees the stored original pointer). Debian's Ceres::ceres is the static
  # libceres.a, built without ASan; its Eigen template instantiations and ours
  # are merged by the linker, so e.g. libceres' BDCSVD (ceres::Covariance)
  # called our JacobiSVD<MatrixXd>::allocate and freed its offset pointer with
  # plain free(): "attempting free on address which was not malloc()-ed".
  # Use libceres' setting everywhere: it adds no assumption, since libceres'
  # own malloc calls already go to ASan's allocator (16-byte aligned on x86-64).
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
# URDF input (codegen/urdf_chain.cc); urdfdom.pc brings urdfdom_headers and console_bridge.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 QUIET)

# The generated code lives in generated/<robot>/; a robot is picked up by
# globbing, so adding one needs no CMake edit (see README, "Adding a robot").
set(RLFJ_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(core)
add_subdirectory(codegen)
add_subdirectory(runtime)
add_subdirectory(verify)
add_subdirectory(identify)
add_subdirectory(deploy)
add_subdirectory(sweep)
add_subdirectory(cli)
# install() and find_package(rlfj) (docs/library.md).
include(cmake/rlfjInstall.cmake)


if(RLFJ_BUILD_TESTS)
  enable_testing()
endif()
# Before tests/, whose install test also imports the installed module; after
# enable_testing(), since its pytest suite is a ctest test.
option(RLFJ_BUILD_PYTHON "Build the Python module rlfj (needs python3-pybind11)" ON)
if(RLFJ_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(RLFJ_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(RLFJ_BUILD_BENCH)
  add_subdirectory(bench)
endif()
