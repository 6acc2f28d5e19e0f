cmake_minimum_required(VERSION 3.25)
project(staygo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STAYGO_BUILD_TESTS "Build the unit tests" ON)
option(STAYGO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(STAYGO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STAYGO_TSAN "Build with ThreadSanitizer (not with STAYGO_SANITIZE)" OFF)
option(STAYGO_WERROR "Treat warnings as errors" OFF)
option(STAYGO_PYTHON "Build the Python module (when Python's headers and pybind11 are found)" ON)
option(STAYGO_FUZZ "Build the libFuzzer targets of fuzz/ (clang; implies STAYGO_SANITIZE)" OFF)
if(STAYGO_FUZZ)
  # One instrumented build serves the sanitizer tests and the fuzzers (scripts/test-sanitizers.sh
  # then scripts/fuzz-all.sh), so CI compiles the libraries once for both.
  set(STAYGO_SANITIZE ON)
endif()

if(STAYGO_SANITIZE)
  # For every target, helper executables in tests/ included, so no object is linked without
  # the sanitizer runtimes.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(STAYGO_TSAN)
  if(STAYGO_SANITIZE)
    message(FATAL_ERROR "STAYGO_TSAN and STAYGO_SANITIZE exclude each other: use two build folders")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(STAYGO_FUZZ)
  # Every object also instrumented for libFuzzer's coverage (the ASan runtime answers its hooks
  # in the test programs); the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake /usr/share/cmake/geographiclib)
include(StaygoModule)

find_package(fmt REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(SQLiteCpp REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

# The Python module (src/python): Debian's python3 (/usr/bin/python3, where python3-numpy and
# python3-pandas are), pybind11-dev. Off in the sanitizer build: a Python interpreter does not
# load ASan-instrumented extensions without LD_PRELOAD.
set(STAYGO_WITH_PYTHON OFF)
if(STAYGO_PYTHON AND NOT STAYGO_SANITIZE)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(Python_FOUND AND pybind11_FOUND)
    set(STAYGO_WITH_PYTHON ON)
  else()
    message(STATUS "staygo: the Python module is off (Python's headers or pybind11 not found)")
  endif()
endif()

# Modules, in dependency order: each folder declares its library with staygo_module(), whose
# DEPS are the modules its files include (the true dependency graph).
set(STAYGO_MODULES core flight mission world learning policies sim app experiments report benchmark
                   sweep storage advisor mavlink vehicle executor)
foreach(module ${STAYGO_MODULES})
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()
add_subdirectory(src/cli)
# The installable library libstaygo, its headers and CMake package, and the install rules of the
# command (src/staygo/README.md); the .deb packages (cmake/StaygoPackaging.cmake).
add_subdirectory(src/staygo)
if(STAYGO_WITH_PYTHON)
  add_subdirectory(src/python)
endif()

if(STAYGO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(rapidcheck REQUIRED)
  add_subdirectory(tests)
endif()
if(STAYGO_FUZZ)
  add_subdirectory(fuzz)
endif()
if(STAYGO_BUILD_BENCHMARKS AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

include(StaygoPackaging)
