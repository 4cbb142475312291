# Case runners and benchmarks as a library (the tests drive them too), and the `fdem`
# program on top.
fdem_library(cases
  dem_case.cpp
  dem_sections.cpp
  bench_dem.cpp
  describe.cpp
  fem_case.cpp
  fe_sections.cpp
  strength_reduction_case.cpp
  memory_checks.cpp
  bench_fem.cpp
  surface_case.cpp
  runout.cpp
  landslide_stages.cpp
  bench_surface.cpp
  bench_bridging.cpp
  bridging_case.cpp
  fe2_case.cpp
  bench_fe2.cpp
  bench_capacity.cpp)
target_link_libraries(fdem_cases PUBLIC fdem_dem fdem_fem fdem_coupling fdem_bridging fdem_fe2)
target_compile_definitions(fdem_cases PRIVATE FDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(fdem fdem_main.cpp)
target_link_libraries(fdem PRIVATE fdem_cases)
set_target_properties(fdem PROPERTIES EXPORT_NAME fdem)
install(TARGETS fdem EXPORT fdemTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
