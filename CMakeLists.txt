cmake_minimum_required(VERSION 3.22)
project(ades VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ADES_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ADES_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ADES_WERROR "Treat warnings as errors" OFF)

# Every target links this: the language standard and the warning set.
add_library(ades_options INTERFACE)
add_library(ades::options ALIAS ades_options)
target_compile_features(ades_options INTERFACE cxx_std_17)
target_compile_options(ades_options INTERFACE -Wall -Wextra $<$<BOOL:${ADES_WERROR}>:-Werror>)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SUMO REQUIRED CONFIG PATHS /usr/share/sumo/cmake)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

set(ADES_SCENARIO_DIR "${PROJECT_SOURCE_DIR}/scenarios")
set(ADES_MODEL_DIR "${PROJECT_SOURCE_DIR}/models")
add_subdirectory(pipeline)
add_subdirectory(sim)
add_subdirectory(renderer)
add_subdirectory(ground_truth)
add_subdirectory(harness)

# Real footage for development; tests skip when it is absent.
set(ADES_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder with the shared real data sets")

if(ADES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ADES_BUILD_BENCH)
  add_subdirectory(bench)
endif()
