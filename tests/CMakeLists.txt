include(GoogleTest)

# fdem_test(NAME SOURCES a.cpp b.cpp LIBS fdem_dem [LABEL long])
# Each test executable is registered test by test, so ctest -R / -L select single tests.
function(fdem_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE FDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FDEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(dem)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fem/CMakeLists.txt)
  add_subdirectory(fem)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cases/CMakeLists.txt)
  add_subdirectory(cases)
endif()
