# Tests that run whole cases through `fdem run`'s runners (fdem_cases) or the `fdem` program:
# every tests/cases/test_*.cpp is one test executable (prefix cases_); test_long_*.cpp files
# are labelled `long`, test_smoke_*.cpp files `smoke` (tests/README.md).
fdem_test_folder(cases LIBS fdem_cases)

# Ctrl-C and SIGTERM keep the output valid (the default case, stopped after 3 s).
foreach(sig INT TERM)
  add_test(NAME DemInterruptBySIG${sig}KeepsOutputValid
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.sh $<TARGET_FILE:fdem>
            ${PROJECT_SOURCE_DIR}/cases/dem_settle/case.json ${sig})
  set_tests_properties(DemInterruptBySIG${sig}KeepsOutputValid PROPERTIES LABELS unit TIMEOUT 120)
endforeach()

# Bad input through the `fdem` program: exit code 1, the file and the place named.
add_test(NAME FdemRunInputErrorsExitWith1
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/input_errors_test.sh $<TARGET_FILE:fdem>
          ${PROJECT_SOURCE_DIR}/cases/dem_settle/case.json)
set_tests_properties(FdemRunInputErrorsExitWith1 PROPERTIES LABELS unit TIMEOUT 60)

# The pictures of the FE² READMEs: scripts/fe2_plots.py on the reduced hollow cylinder
# (/usr/bin/python3 with Debian's h5py, numpy and matplotlib, installed by scripts/setup.sh).
add_test(NAME Fe2Plots.ReducedHollowCylinderPictures
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/test_fe2_plots.sh $<TARGET_FILE:fdem>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test_out/fe2_plots)
set_tests_properties(Fe2Plots.ReducedHollowCylinderPictures PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT HDF5_USE_FILE_LOCKING=FALSE)

# ParaView opens the output (pvpython, headless under Xvfb) and scripts/paraview_view.py
# draws it (Debian packages paraview, python3-paraview, xvfb, ffmpeg from scripts/setup.sh).
add_test(NAME ParaView.OpensSurfaceRunAndDrawsDisksAsCircles
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/test_paraview_view.sh $<TARGET_FILE:fdem>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test_out/paraview_view)
set_tests_properties(ParaView.OpensSurfaceRunAndDrawsDisksAsCircles PROPERTIES LABELS unit
                     TIMEOUT 600 ENVIRONMENT HDF5_USE_FILE_LOCKING=FALSE)
# Faults injected into a running `fdem` (docs/reliability.md): SIGTERM and SIGKILL mid-run
# (the output stays readable; --restart from the checkpoint ends with the uninterrupted
# run's output, bit for bit) and a file-size limit as a full disk (exit 2, a clear message,
# the outputs before it readable).
foreach(fault sigterm sigkill fsize)
  add_test(NAME FdemFault.${fault}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.sh $<TARGET_FILE:fdem>
            ${CMAKE_CURRENT_SOURCE_DIR}/fault_settle.json ${fault})
  set_tests_properties(FdemFault.${fault} PROPERTIES LABELS unit TIMEOUT 180
                       ENVIRONMENT HDF5_USE_FILE_LOCKING=FALSE)
endforeach()
# The sweep of cases/column_collapse over the aspect ratio (0.5 ... 8, about 2000 disks each,
# several minutes): every deposit at rest, the runout against the published laws
# (cases/column_collapse/README.md). Writes the sweep and its figure under test_out/.
add_test(NAME ColumnCollapse.SweepFollowsThePublishedRunoutLaws
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cases/column_collapse/column_collapse.py sweep
          $<TARGET_FILE:fdem> ${PROJECT_BINARY_DIR}/test_out/column_collapse --check)
set_tests_properties(ColumnCollapse.SweepFollowsThePublishedRunoutLaws PROPERTIES LABELS long
                     TIMEOUT 3600 ENVIRONMENT HDF5_USE_FILE_LOCKING=FALSE)

# `fdem bench dem --capacity`: the copies, their sum and the efficiency are printed (no timing
# is checked); a bad --threads exits with 1.
add_test(NAME FdemBenchCapacityPrintsEfficiency
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_capacity_test.sh $<TARGET_FILE:fdem>)
set_tests_properties(FdemBenchCapacityPrintsEfficiency PROPERTIES LABELS unit TIMEOUT 120)
