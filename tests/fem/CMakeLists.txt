fdem_test(test_fem SOURCES test_patch.cpp test_cantilever.cpp test_lame.cpp test_explicit.cpp test_mohr_coulomb.cpp test_footing.cpp test_gmsh.cpp test_loads.cpp LIBS fdem_fem)
if(TARGET fdem_cases)
  fdem_test(test_fem_cases SOURCES test_cases.cpp LIBS fdem_cases)
endif()
