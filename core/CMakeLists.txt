add_library(fdem_core
  params.cpp
  h5_file.cpp
  xdmf.cpp
  progress.cpp
  interrupt.cpp
  run_meta.cpp)
target_include_directories(fdem_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fdem_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE ${HDF5_C_LIBRARIES})
target_include_directories(fdem_core PRIVATE ${HDF5_C_INCLUDE_DIRS})
set_source_files_properties(run_meta.cpp PROPERTIES COMPILE_DEFINITIONS
  "FDEM_VERSION=\"${PROJECT_VERSION}\";FDEM_GIT_REVISION=\"${FDEM_GIT_REVISION}\"")
