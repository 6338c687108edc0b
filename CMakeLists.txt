cmake_minimum_required(VERSION 3.22)
project(quicksand VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(QUICKSAND_BUILD_TESTS "Build the Catch2 test suite" ON)
option(QUICKSAND_WERROR "Treat warnings as errors" OFF)

set(QUICKSAND_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# GCC 12 reports a false -Wrestrict inside libstdc++'s string concatenation at -O2 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND QUICKSAND_WARNINGS -Wno-restrict)
endif()
if(QUICKSAND_WERROR)
  list(APPEND QUICKSAND_WARNINGS -Werror)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI REQUIRED COMPONENTS C CXX)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

# --- closures: pure physics, Eigen only. Nothing of PETSc, MPI or I/O may enter here:
# the link line below is the rule's enforcement.
file(GLOB_RECURSE QUICKSAND_CLOSURE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/closures/*.cpp)
add_library(quicksand_closures STATIC ${QUICKSAND_CLOSURE_SOURCES})
target_include_directories(quicksand_closures PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quicksand_closures PUBLIC Eigen3::Eigen)
target_compile_options(quicksand_closures PRIVATE ${QUICKSAND_WARNINGS})

# --- core: scene, physics resolution, I/O, solvers (PETSc, HDF5, MPI)
file(GLOB_RECURSE QUICKSAND_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM QUICKSAND_CORE_SOURCES ${PROJECT_SOURCE_DIR}/src/main.cpp)
add_library(quicksand_core STATIC ${QUICKSAND_CORE_SOURCES})
target_include_directories(quicksand_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(quicksand_core PUBLIC quicksand_closures PkgConfig::PETSC PkgConfig::HDF5
                      PkgConfig::TOMLPP MPI::MPI_CXX MPI::MPI_C)
target_compile_definitions(quicksand_core PUBLIC QUICKSAND_VERSION="${PROJECT_VERSION}")
# OpenMP threads for the DEM's contact loop (DemSettings::threads; serial unless asked).
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(quicksand_core PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_options(quicksand_core PRIVATE ${QUICKSAND_WARNINGS})
# The DEM's contact loop takes several square roots per contact: without errno to set (nothing
# reads it), each is one instruction instead of an instruction, a test and a rarely taken call.
# The results are bit for bit the same.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/dem/engine.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

add_executable(quicksand src/main.cpp)
target_link_libraries(quicksand PRIVATE quicksand_core)
target_compile_options(quicksand PRIVATE ${QUICKSAND_WARNINGS})

# Benchmarks print figures; they are not tests (cmake --build build --target benchmark-tfm-jet).
add_custom_target(benchmark-tfm-jet
  COMMAND ${PROJECT_SOURCE_DIR}/validation/benchmark_tfm_jet/run.sh
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DEPENDS quicksand USES_TERMINAL)

# The DEM benchmark: particle-steps per second on LIGGGHTS's settled-bed scene
# (cmake --build build --target benchmark-dem).
add_executable(quicksand_dem_benchmark validation/benchmark_dem/benchmark_dem.cpp)
target_link_libraries(quicksand_dem_benchmark PRIVATE quicksand_core)
target_compile_options(quicksand_dem_benchmark PRIVATE ${QUICKSAND_WARNINGS})
add_custom_target(benchmark-dem
  COMMAND ${PROJECT_SOURCE_DIR}/validation/benchmark_dem/run.sh
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DEPENDS quicksand_dem_benchmark USES_TERMINAL)

if(QUICKSAND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
