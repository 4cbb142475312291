fdem_test(test_fem SOURCES test_patch.cpp test_cantilever.cpp test_lame.cpp test_explicit.cpp test_mohr_coulomb.cpp test_footing.cpp test_gmsh.cpp test_loads.cpp test_newton_predictor.cpp test_newton_stagnation.cpp test_newton_constant_load.cpp test_displacement_control.cpp test_absorbing.cpp test_strength_reduction.cpp test_mixed_mesh.cpp test_gmsh_slope.cpp LIBS fdem_fem)
fdem_test(test_fem_long SOURCES test_footing_long.cpp test_strength_reduction_long.cpp LIBS fdem_fem LABEL long)
fdem_test(test_second_gradient SOURCES test_second_gradient.cpp LIBS fdem_fem)
