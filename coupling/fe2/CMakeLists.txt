# FE² multiscale module (docs/theory.md §6): a periodic DEM RVE as the material of every Gauss
# point of a quasi-static FE model. Depends on dem/ and fem/ (and core/ through them).
fdem_library(fe2
  rve_snapshot.cpp
  rve_symmetry.cpp
  rve_solve.cpp
  rve_tangent.cpp
  rve_preparation.cpp
  rve_iterate_start.cpp
  rve_material.cpp
  rve_cache.cpp
  rve_source.cpp
  dem_reference.cpp
  fe2_checkpoint.cpp
  fe2_restart.cpp
  fe2_settle.cpp
  fe2_output.cpp
  fe2_distribution.cpp
  rve_message.cpp
  fe2_run.cpp)
target_link_libraries(fdem_fe2 PUBLIC fdem_dem fdem_fem)
