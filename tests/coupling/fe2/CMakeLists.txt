# Every tests/coupling/fe2/test_*.cpp is one test executable (prefix fe2_); test_long_*.cpp
# files are labelled `long` (not run by default).
fdem_test_folder(fe2 LIBS fdem_cases fdem_fe2)
