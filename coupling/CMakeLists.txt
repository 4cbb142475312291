# coupling/: the surface FE-DEM coupling (CGAL, library fdem_coupling) and, in fe2/, the
# FE² multiscale module (library fdem_fe2). Each is built when its sources exist.
file(GLOB FDEM_COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(FDEM_COUPLING_SOURCES)
  find_package(CGAL REQUIRED)
  add_library(fdem_coupling ${FDEM_COUPLING_SOURCES})
  target_link_libraries(fdem_coupling PUBLIC fdem_dem fdem_fem PRIVATE CGAL::CGAL)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fe2/CMakeLists.txt)
  add_subdirectory(fe2)
endif()
