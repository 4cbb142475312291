# The installed package serves another CMake project: install this build into a scratch
# prefix, then configure, build and run tests/install/consumer/ (find_package(fdem)) on it.
add_test(NAME Install.OutsideProjectBuildsAgainstThePackage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${PROJECT_BINARY_DIR}/test_out/install
                 ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(Install.OutsideProjectBuildsAgainstThePackage PROPERTIES LABELS unit
                     TIMEOUT 300 ENVIRONMENT "${FDEM_TEST_ENVIRONMENT}")
