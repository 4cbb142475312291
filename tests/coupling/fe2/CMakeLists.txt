# Every tests/coupling/fe2/test_*.cpp is one test executable (prefix fe2_); test_long_*.cpp
# files are labelled `long` (not run by default).
fdem_test_folder(fe2 LIBS fdem_cases fdem_fe2)

# The pictures of the FE² READMEs: scripts/fe2_plots.py on the reduced hollow cylinder
# (/usr/bin/python3 with Debian's h5py, numpy and matplotlib, installed by scripts/setup.sh).
add_test(NAME Fe2Plots.ReducedHollowCylinderPictures
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/scripts/test_fe2_plots.sh $<TARGET_FILE:fdem>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test_out/fe2_plots)
set_tests_properties(Fe2Plots.ReducedHollowCylinderPictures PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT HDF5_USE_FILE_LOCKING=FALSE)
