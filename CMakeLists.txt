cmake_minimum_required(VERSION 3.25)
project(howl VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(HOWL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HOWL_BUILD_CLIENT "Build the graphical client (needs GLFW, OpenGL, Dear ImGui)" ON)
option(HOWL_BUILD_FUZZERS "Build libFuzzer harnesses (needs clang)" OFF)
# Off for a server-only image build (Dockerfile), which then needs no GTest, Benchmark or Python.
option(HOWL_BUILD_TESTS "Build the tests, benchmarks and test tools (needs GTest, Google Benchmark, Python 3)" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_compile_options(-Wall -Wextra -Wpedantic)
if(HOWL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

# Where the committed assets live; binaries default to these paths.
set(HOWL_ASSET_DIR ${CMAKE_SOURCE_DIR}/assets)

enable_testing()
add_subdirectory(common)
add_subdirectory(assets)
add_subdirectory(server)
add_subdirectory(client)
if(HOWL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
