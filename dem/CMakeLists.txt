# The DEM core (docs/theory.md §2); depends on core only.
fdem_library(dem
  particles.cpp
  pair_list.cpp
  neighbor_search.cpp
  dem_system.cpp
  packing.cpp
  polygon_fill.cpp
  dem_state_io.cpp
  dem_checkpoint.cpp
  dem_writer.cpp
  lattice_continuum.cpp
  lattice_strip.cpp)
target_link_libraries(fdem_dem PUBLIC fdem_core)
