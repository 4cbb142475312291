cmake_minimum_required(VERSION 3.20)
# C is needed by find_package(HDF5 COMPONENTS C).
project(fdem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# OFF, ON (= address,undefined) or a -fsanitize= list, e.g. address,undefined or thread
# (docs/building.md); a finding stops the program (no recovery), so a test fails on it.
set(FDEM_SANITIZE OFF CACHE STRING "Sanitizers: OFF, ON (address,undefined) or a -fsanitize= list")
option(FDEM_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; docs/reliability.md)" OFF)
option(FDEM_NATIVE "Tune for the build machine (-march=native)" ON)
option(FDEM_TESTS "Build the test suite" ON)
option(FDEM_WERROR "Treat compiler warnings as errors (CI)" OFF)
# FE² over MPI (docs/building.md): on whenever an MPI for C++ is found (OpenMPI from
# scripts/setup.sh); OFF builds the one-rank fdem (core/mpi_context.cpp without MPI).
find_package(MPI QUIET COMPONENTS CXX)
option(FDEM_MPI "Distribute the FE² RVEs over MPI ranks (mpirun -np N fdem run ...)" ${MPI_CXX_FOUND})
if(FDEM_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

add_compile_options(-Wall -Wextra)
if(FDEM_WERROR)
  add_compile_options(-Werror)
endif()
# sqrt without the errno check (no code reads errno): keeps contact kernels branch-free.
add_compile_options(-fno-math-errno)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
  if(FDEM_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()
if(FDEM_SANITIZE)
  set(FDEM_SANITIZERS ${FDEM_SANITIZE})
  if(FDEM_SANITIZE MATCHES "^(ON|on|On|TRUE|true|YES|yes|1)$")
    set(FDEM_SANITIZERS address,undefined)
  endif()
  add_compile_options(-fsanitize=${FDEM_SANITIZERS} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FDEM_SANITIZERS})
endif()
if(FDEM_FUZZ)
  # Coverage for libFuzzer in every fdem library; the fuzz_* programs link its main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CGAL REQUIRED)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(FDEM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fdem)

# fdem_library(<layer> <sources>...): the library fdem_<layer> of the calling folder, with
# the alias fdem::<layer> (the name it is exported under), installed with the folder's
# headers under include/fdem/<folder>/ (code includes them as "<folder>/x.hpp").
function(fdem_library layer)
  add_library(fdem_${layer} ${ARGN})
  add_library(fdem::${layer} ALIAS fdem_${layer})
  set_target_properties(fdem_${layer} PROPERTIES EXPORT_NAME ${layer})
  install(TARGETS fdem_${layer} EXPORT fdemTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fdem/${folder})
endfunction()

# Git revision recorded in every output file (/meta attributes).
execute_process(COMMAND git rev-parse --short HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE FDEM_GIT_REVISION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT FDEM_GIT_REVISION)
  set(FDEM_GIT_REVISION "unknown")
endif()
# Re-run this configuration when HEAD moves (a commit, a checkout), so that an incremental
# build does not stamp its outputs with the revision of its first configuration (only
# core/run_meta.cpp is recompiled).
execute_process(COMMAND git rev-parse --git-dir --symbolic-full-name HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE FDEM_GIT_HEAD_INFO
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(FDEM_GIT_HEAD_INFO)
  string(REPLACE "\n" ";" FDEM_GIT_HEAD_INFO "${FDEM_GIT_HEAD_INFO}")
  list(GET FDEM_GIT_HEAD_INFO 0 FDEM_GIT_DIR)
  get_filename_component(FDEM_GIT_DIR "${FDEM_GIT_DIR}" ABSOLUTE BASE_DIR ${CMAKE_SOURCE_DIR})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${FDEM_GIT_DIR}/HEAD")
  list(LENGTH FDEM_GIT_HEAD_INFO FDEM_GIT_N)
  if(FDEM_GIT_N GREATER 1)
    list(GET FDEM_GIT_HEAD_INFO 1 FDEM_GIT_REF)
    if(EXISTS "${FDEM_GIT_DIR}/${FDEM_GIT_REF}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${FDEM_GIT_DIR}/${FDEM_GIT_REF}")
    endif()
  endif()
endif()

add_subdirectory(core)
add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(cases)

# The package: `cmake --install build --prefix P` gives P/bin/fdem, P/include/fdem/...,
# P/lib/libfdem_*.a and P/lib/cmake/fdem/, for find_package(fdem) (docs/building.md).
install(EXPORT fdemTargets NAMESPACE fdem:: DESTINATION ${FDEM_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/fdemConfig.cmake.in ${PROJECT_BINARY_DIR}/fdemConfig.cmake
                              INSTALL_DESTINATION ${FDEM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fdemConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fdemConfig.cmake ${PROJECT_BINARY_DIR}/fdemConfigVersion.cmake
        DESTINATION ${FDEM_INSTALL_CMAKEDIR})

if(FDEM_TESTS OR FDEM_FUZZ)
  enable_testing()
endif()
add_subdirectory(fuzz)  # after enable_testing: its fuzz tests are registered
if(FDEM_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
