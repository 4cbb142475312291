# Tests that run whole cases through `fdem run`'s runners (fdem_cases) or the `fdem` program:
# every tests/cases/test_*.cpp is one test executable (prefix cases_); test_long_*.cpp files
# are labelled `long`, test_smoke_*.cpp files `smoke` (tests/README.md).
fdem_test_folder(cases LIBS fdem_cases)

# Ctrl-C and SIGTERM keep the output valid (the default case, stopped after 3 s).
foreach(sig INT TERM)
  add_test(NAME DemInterruptBySIG${sig}KeepsOutputValid
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_test.sh $<TARGET_FILE:fdem>
            ${PROJECT_SOURCE_DIR}/cases/dem_settle/case.json ${sig})
  set_tests_properties(DemInterruptBySIG${sig}KeepsOutputValid PROPERTIES LABELS unit TIMEOUT 120
                       ENVIRONMENT "${FDEM_TEST_ENVIRONMENT}")
endforeach()

# Bad input through the `fdem` program: exit code 1, the file and the place named.
add_test(NAME FdemRunInputErrorsExitWith1
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/input_errors_test.sh $<TARGET_FILE:fdem>
          ${PROJECT_SOURCE_DIR}/cases/dem_settle/case.json)
set_tests_properties(FdemRunInputErrorsExitWith1 PROPERTIES LABELS unit TIMEOUT 60
                     ENVIRONMENT "${FDEM_TEST_ENVIRONMENT}")

# The pictures of the FE² READMEs: scripts/fe2_plots.py on the reduced hollow cylinder
# (/usr/bin/python3 with Debian's h5py, numpy and matplotlib, installed by scripts/setup.sh).
add_test(NAME Fe2Plots.ReducedHollowCylinderPictures
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/test_fe2_plots.sh $<TARGET_FILE:fdem>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test_out/fe2_plots)
set_tests_properties(Fe2Plots.ReducedHollowCylinderPictures PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT "${FDEM_TEST_ENVIRONMENT}")

# ParaView opens the output (pvpython, headless under Xvfb) and scripts/paraview_view.py
# draws it (Debian packages paraview, python3-paraview, xvfb, ffmpeg from scripts/setup.sh).
add_test(NAME ParaView.OpensSurfaceRunAndDrawsDisksAsCircles
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/test_paraview_view.sh $<TARGET_FILE:fdem>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test_out/paraview_view)
set_tests_properties(ParaView.OpensSurfaceRunAndDrawsDisksAsCircles PROPERTIES LABELS unit
                     TIMEOUT 600 ENVIRONMENT "${FDEM_TEST_ENVIRONMENT}")
# Faults injected into a running `fdem` (docs/reliability.md): SIGTERM and SIGKILL mid-run
# (the output stays readable; --restart from the checkpoint ends with the uninterrupted
# run's output, bit for bit) and a file-size limit as a full disk (exit 2, a clear message,
# the outputs before it readable).
foreach(fault sigterm sigkill fsize)
  add_test(NAME FdemFault.${fault}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.sh $<TARGET_FILE:fdem>
            ${CMAKE_CURRENT_SOURCE_DIR}/fault_settle.json ${fault})
  set_tests_properties(FdemFault.${fault} PROPERTIES LABELS unit TIMEOUT 180
                       ENVIRONMENT "${FDEM_TEST_ENVIRONMENT}")
endforeach()
# The same faults in an explicit FE, a static (Newton) FE and a surface-coupled run; the
# file-size limit (KiB) of each falls after its first few outputs.
foreach(kind_limit fe_explicit:1000 fe_static:400 surface:400)
  string(REPLACE ":" ";" kl ${kind_limit})
  list(GET kl 0 kind)
  list(GET kl 1 limit)
  foreach(fault sigterm sigkill fsize)
    add_test(NAME FdemFault.${kind}_${fault}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.sh $<TARGET_FILE:fdem>
              ${CMAKE_CURRENT_SOURCE_DIR}/fault_${kind}.json ${fault} ${limit})
    set_tests_properties(FdemFault.${kind}_${fault} PROPERTIES LABELS unit TIMEOUT 180
                         ENVIRONMENT "${FDEM_TEST_ENVIRONMENT}")
  endforeach()
endforeach()
# The sweep of cases/column_collapse over the aspect ratio (0.5 ... 8, about 2000 disks each,
# several minutes): every deposit at rest, the runout against the published laws
# (cases/column_collapse/README.md). Writes the sweep and its figure under test_out/.
add_test(NAME ColumnCollapse.SweepFollowsThePublishedRunoutLaws
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cases/column_collapse/column_collapse.py sweep
          $<TARGET_FILE:fdem> ${PROJECT_BINARY_DIR}/test_out/column_collapse --check)
set_tests_properties(ColumnCollapse.SweepFollowsThePublishedRunoutLaws PROPERTIES LABELS long
                     TIMEOUT 3600 ENVIRONMENT HDF5_USE_FILE_LOCKING=FALSE)
# FE² over MPI ranks (tests/cases/mpi_test.sh): `mpirun -np 2 --oversubscribe` on the
# loopback interface only; skipped (77) when fdem is built without FDEM_MPI. CI runs as
# root, which OpenMPI refuses unless told. Under AddressSanitizer (scripts/sanitize.sh all)
# the leak check is off for these runs: OpenMPI's plugins, unloaded at MPI_Finalize, leave
# allocations LeakSanitizer reports in unknown modules (address and UB checks stay on).
foreach(mode bits restart failure refuse)
  add_test(NAME FdemMpi.${mode}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:fdem>
            ${CMAKE_CURRENT_SOURCE_DIR}/mpi_fe2_small.json ${mode} ${FDEM_MPI})
  set_tests_properties(FdemMpi.${mode} PROPERTIES LABELS mpi TIMEOUT 300 SKIP_RETURN_CODE 77
    ENVIRONMENT "${FDEM_TEST_ENVIRONMENT};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl=self,tcp;OMPI_MCA_btl_tcp_if_include=lo;OMPI_MCA_oob_tcp_if_include=lo;OMPI_MCA_rmaps_base_oversubscribe=1;ASAN_OPTIONS=detect_leaks=0")
endforeach()
# Mesh objectivity of the second-gradient model (cases/fe_biaxial_softening/README.md): a
# softening Mohr-Coulomb biaxial test on three meshes with and without the regularization;
# band width and orientation agree within 10 % across meshes with it. Several minutes.
add_test(NAME FeBiaxialSoftening.SecondGradientBandsAgreeAcrossThreeMeshes
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cases/fe_biaxial_softening/biaxial.py run
          $<TARGET_FILE:fdem> ${PROJECT_BINARY_DIR}/test_out/fe_biaxial_softening --check)
set_tests_properties(FeBiaxialSoftening.SecondGradientBandsAgreeAcrossThreeMeshes PROPERTIES
                     LABELS long TIMEOUT 7200 ENVIRONMENT HDF5_USE_FILE_LOCKING=FALSE)

# `fdem bench dem --capacity`: the copies, their sum and the efficiency are printed (no timing
# is checked); a bad --threads exits with 1.
add_test(NAME FdemBenchCapacityPrintsEfficiency
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_capacity_test.sh $<TARGET_FILE:fdem>)
set_tests_properties(FdemBenchCapacityPrintsEfficiency PROPERTIES LABELS unit TIMEOUT 120
                     ENVIRONMENT "${FDEM_TEST_ENVIRONMENT}")
