# Every tests/dem/test_*.cpp is one test executable (its tests registered one by one);
# test_long_*.cpp files are labelled `long` (not run by default).
fdem_test_folder(dem LIBS fdem_cases)

# Ctrl-C and SIGTERM keep the output valid (the default case, stopped after 3 s).
foreach(sig INT TERM)
  add_test(NAME DemInterruptBySIG${sig}KeepsOutputValid
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.sh $<TARGET_FILE:fdem>
            ${PROJECT_SOURCE_DIR}/cases/dem_settle/case.json ${sig})
  set_tests_properties(DemInterruptBySIG${sig}KeepsOutputValid PROPERTIES LABELS unit TIMEOUT 120)
endforeach()
