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

# Ctrl-C and SIGTERM keep the output valid (the default case, stopped after 3 s).
foreach(sig INT TERM)
  add_test(NAME DemInterruptBySIG${sig}KeepsOutputValid
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.sh $<TARGET_FILE:fdem>
            ${PROJECT_SOURCE_DIR}/cases/dem_settle/case.json ${sig})
  set_tests_properties(DemInterruptBySIG${sig}KeepsOutputValid PROPERTIES LABELS unit TIMEOUT 120)
endforeach()
