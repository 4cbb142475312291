# the fem library: see docs/theory.md §3 (depends only on core)
fdem_library(fem
  quadrature.cpp
  reference_element.cpp
  element_t3.cpp
  element_t6.cpp
  element_q4.cpp
  element_q8.cpp
  mesh.cpp
  mesh_generators.cpp
  linear_elastic.cpp
  mohr_coulomb.cpp
  model.cpp
  assembly.cpp
  time_function.cpp
  loads.cpp
  newton_solver.cpp
  lumped_mass.cpp
  absorbing_boundary.cpp
  explicit_solver.cpp
  geostatic.cpp
  strength_reduction.cpp
  explicit_checkpoint.cpp
  fe_output.cpp
  gmsh_reader.cpp
  elastic_kernel.cpp)
target_link_libraries(fdem_fem PUBLIC fdem_core)
