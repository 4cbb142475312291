# Every tests/coupling/fe2/test_*.cpp is one test executable (prefix fe2_); files named
# test_long_*.cpp are labelled `long` (not run by default).
file(GLOB fe2_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${fe2_tests})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^test_long_")
    fdem_test(fe2_${name} SOURCES ${src} LIBS fdem_cases fdem_fe2 LABEL long)
  else()
    fdem_test(fe2_${name} SOURCES ${src} LIBS fdem_cases fdem_fe2)
  endif()
endforeach()
