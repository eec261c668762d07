cmake_minimum_required(VERSION 3.25)
project(ceilsim VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(CEILSIM_WERROR "Treat warnings as errors (CI)" OFF)
option(CEILSIM_SANITIZE "Build with ASan/UBSan" OFF)
option(CEILSIM_GUI "Build the Dear ImGui front end" ON)
# A fuzz tree (tools/fuzz.sh: build-fuzz/, clang): the engine instrumented for libFuzzer with
# ASan + UBSan and the targets in fuzz/; the app, tests and tools are not built there.
option(CEILSIM_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(CeilsimWarnings)
include(CeilsimEmbed)

if(CEILSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)

enable_testing()

if(CEILSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CEILSIM_FUZZ needs clang (CC=clang-14 CXX=clang++-14); found ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Each engine module lives in engine/<module>/ with its own CMakeLists.txt.
file(GLOB CEILSIM_ENGINE_MODULES LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/engine/*)
foreach(dir ${CEILSIM_ENGINE_MODULES})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(CEILSIM_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()
add_subdirectory(app)
add_subdirectory(tests)
add_subdirectory(tools)
add_subdirectory(fuzz)
