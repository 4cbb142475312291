# Every tests/dem/test_*.cpp is one test executable (its tests registered one by one).
# Files named test_long_*.cpp are labelled `long` (not run by default).
file(GLOB dem_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${dem_tests})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^test_long_")
    fdem_test(dem_${name} SOURCES ${src} LIBS fdem_cases LABEL long)
  else()
    fdem_test(dem_${name} SOURCES ${src} LIBS fdem_cases)
  endif()
endforeach()
