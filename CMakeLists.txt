cmake_minimum_required(VERSION 3.20)
project(slosh VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(SLOSH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SLOSH_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; docs/fuzzing-and-sanitizers.md)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(httplib REQUIRED)
find_package(Threads REQUIRED)

# Warnings as errors on our own targets only (third-party headers come in as SYSTEM).
function(slosh_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endfunction()

# Layers, one direction of dependency: core <- io <- api <- server / cli.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(api)
add_subdirectory(server)
add_subdirectory(cli)
add_subdirectory(bench)
add_subdirectory(examples)

if(SLOSH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SLOSH_FUZZ)
  add_subdirectory(fuzz)
endif()
