include(GoogleTest)

# The main() of every test program (tests/support/test_main.cpp: one OpenMP thread unless a
# test asks for more). OpenMP threads sleep rather than spin at barriers: ctest runs tests
# side by side, and spinning threads of two tests on two cores made a 2-s test take 28 s.
add_library(fdem_test_main STATIC support/test_main.cpp)
target_link_libraries(fdem_test_main PUBLIC GTest::gtest OpenMP::OpenMP_CXX)
# The same for the tests that run scripts and the fdem program (add_test).
set(FDEM_TEST_ENVIRONMENT OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive HDF5_USE_FILE_LOCKING=FALSE)

# fdem_test(NAME SOURCES a.cpp b.cpp LIBS fdem_dem [LABEL unit|smoke|long|perf])
# Each test executable is registered test by test, so ctest -R / -L select single tests.
# The labels are described in tests/README.md (default: unit).
function(fdem_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} fdem_test_main)
  # tests/support/ and the other test headers are included from the project root.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE FDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  # One variable only: gtest_discover_tests of CMake 3.25 splits a list-valued property.
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} ENVIRONMENT OMP_WAIT_POLICY=passive
                       DISCOVERY_TIMEOUT 60)
endfunction()

# fdem_test_folder(PREFIX LIBS a b): every test_*.cpp of the calling folder is one test
# executable PREFIX_<file>; files named test_long_*.cpp are labelled `long`, files named
# test_smoke_*.cpp `smoke`, the others `unit`.
function(fdem_test_folder prefix)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
  foreach(src ${srcs})
    get_filename_component(name ${src} NAME_WE)
    if(name MATCHES "^test_long_")
      fdem_test(${prefix}_${name} SOURCES ${src} LIBS ${T_LIBS} LABEL long)
    elseif(name MATCHES "^test_smoke_")
      fdem_test(${prefix}_${name} SOURCES ${src} LIBS ${T_LIBS} LABEL smoke)
    else()
      fdem_test(${prefix}_${name} SOURCES ${src} LIBS ${T_LIBS})
    endif()
  endforeach()
endfunction()

add_subdirectory(core)
add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(cases)
add_subdirectory(fuzz)
add_subdirectory(install)
