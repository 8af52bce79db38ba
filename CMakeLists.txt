cmake_minimum_required(VERSION 3.25)
project(cleave VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CLEAVE_NATIVE "Optimise for the machine that builds (-march=native)" ON)
option(CLEAVE_BUILD_TESTS "doctest unit and verification tests" ON)
option(CLEAVE_SANITIZE "AddressSanitizer + UBSan build" OFF)
option(CLEAVE_FUZZ "libFuzzer target over the deck reader (needs clang)" OFF)
option(CLEAVE_WITH_OPENMP "OpenMP threads in the element kernels" ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(FeatureSummary)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(SuiteSparse REQUIRED COMPONENTS CHOLMOD UMFPACK)
if(CLEAVE_WITH_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_library(cleave_options INTERFACE)
target_compile_options(cleave_options INTERFACE -Wall -Wextra -Wno-missing-field-initializers -fno-math-errno)
if(CLEAVE_NATIVE AND NOT CLEAVE_FUZZ)
  target_compile_options(cleave_options INTERFACE -march=native)
endif()
if(CLEAVE_SANITIZE)
  target_compile_options(cleave_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(cleave_options INTERFACE -fsanitize=address,undefined)
endif()

# One library: each folder of src/ is one module (core, deck, model, elements, laws,
# solvers, output); the sources are collected per folder so adding a file needs no edit here.
file(GLOB_RECURSE CLEAVE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(FILTER CLEAVE_SOURCES EXCLUDE REGEX "/src/app/")
add_library(cleave_lib STATIC ${CLEAVE_SOURCES})
target_include_directories(cleave_lib PUBLIC ${PROJECT_SOURCE_DIR}/include)
# core/memory.cpp replaces the global operator new (big blocks on huge pages), except where a
# sanitizer or fuzzer runtime brings its own.
if(NOT CLEAVE_SANITIZE AND NOT CLEAVE_FUZZ)
  target_compile_definitions(cleave_lib PRIVATE CLEAVE_REPLACE_NEW)
endif()
target_link_libraries(cleave_lib PUBLIC cleave_options Eigen3::Eigen
  PRIVATE hdf5::hdf5 SuiteSparse::CHOLMOD SuiteSparse::UMFPACK)
if(TARGET hdf5::hdf5)
else()
  target_include_directories(cleave_lib PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(cleave_lib PRIVATE ${HDF5_C_LIBRARIES})
endif()
if(OpenMP_CXX_FOUND)
  target_link_libraries(cleave_lib PUBLIC OpenMP::OpenMP_CXX)
endif()

file(GLOB CLEAVE_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/app/*.cpp)
add_executable(cleave ${CLEAVE_APP_SOURCES})
target_link_libraries(cleave PRIVATE cleave_lib)

if(CLEAVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

feature_summary(WHAT ALL)
