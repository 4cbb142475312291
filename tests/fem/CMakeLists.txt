fdem_test(test_fem SOURCES test_patch.cpp test_cantilever.cpp test_lame.cpp test_explicit.cpp test_mohr_coulomb.cpp test_footing.cpp LIBS fdem_fem)
