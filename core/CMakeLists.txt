# core/: vocabulary types, parameters, HDF5/XDMF output (docs/theory.md §1). Every other
# library links it and gets the include root and the public dependencies from it.
fdem_library(core
  params.cpp
  h5_file.cpp
  xdmf.cpp
  progress.cpp
  interrupt.cpp
  run_meta.cpp
  run_checkpoint.cpp
  memory_budget.cpp
  mpi_context.cpp)
target_include_directories(fdem_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fdem>)
target_link_libraries(fdem_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE hdf5::hdf5)
# MPI stays behind core/mpi_context.hpp: only that file sees mpi.h (FDEM_WITH_MPI).
if(FDEM_MPI)
  target_link_libraries(fdem_core PRIVATE MPI::MPI_CXX)
  set_source_files_properties(mpi_context.cpp PROPERTIES COMPILE_DEFINITIONS FDEM_WITH_MPI)
endif()
# Eigen's fixed-size types are aligned for the instruction set (Matrix2d: 32 bytes with AVX,
# 16 without), so code that shares them with these libraries must be compiled for the same
# one: the installed targets pass -march=native on (the build tree has it already).
if(FDEM_NATIVE AND CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(fdem_core INTERFACE $<INSTALL_INTERFACE:-march=native>)
endif()
# Sanitized libraries need the sanitizer runtimes in whatever links them.
if(FDEM_SANITIZE)
  target_link_options(fdem_core INTERFACE $<INSTALL_INTERFACE:-fsanitize=${FDEM_SANITIZERS}>)
endif()
set_source_files_properties(run_meta.cpp PROPERTIES COMPILE_DEFINITIONS
  "FDEM_VERSION=\"${PROJECT_VERSION}\";FDEM_GIT_REVISION=\"${FDEM_GIT_REVISION}\"")
