# Case runners and benchmarks as a library (the tests drive them too), and the `fdem`
# program on top.
add_library(fdem_cases dem_case.cpp dem_sections.cpp bench_dem.cpp describe.cpp)
target_link_libraries(fdem_cases PUBLIC fdem_dem)
target_compile_definitions(fdem_cases PRIVATE FDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fem_case.cpp AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_fem.cpp)
  target_sources(fdem_cases PRIVATE fem_case.cpp fe_sections.cpp bench_fem.cpp)
  target_link_libraries(fdem_cases PUBLIC fdem_fem)
  target_compile_definitions(fdem_cases PUBLIC FDEM_WITH_FEM=1)
endif()
# Surface coupling (coupling/, CGAL) and FE² (coupling/fe2/) runners, when present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/surface_case.cpp AND TARGET fdem_coupling)
  target_sources(fdem_cases PRIVATE surface_case.cpp bench_surface.cpp)
  target_link_libraries(fdem_cases PUBLIC fdem_coupling)
  target_compile_definitions(fdem_cases PUBLIC FDEM_WITH_SURFACE=1)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fe2_case.cpp AND TARGET fdem_fe2)
  target_sources(fdem_cases PRIVATE fe2_case.cpp bench_fe2.cpp)
  target_link_libraries(fdem_cases PUBLIC fdem_fe2)
  target_compile_definitions(fdem_cases PUBLIC FDEM_WITH_FE2=1)
endif()

add_executable(fdem fdem_main.cpp)
target_link_libraries(fdem PRIVATE fdem_cases)
