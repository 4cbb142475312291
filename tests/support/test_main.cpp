// main() of every test program: GoogleTest's, after setting one OpenMP thread as the
// default. ctest runs two tests side by side on two cores, and a test whose threads wait
// for a descheduled partner at every barrier runs ten times slower; the thread tests ask
// for 1 and 2 threads themselves. FDEM_TEST_THREADS=N overrides the default.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdlib>

int main(int argc, char** argv) {
  const char* threads = std::getenv("FDEM_TEST_THREADS");
  omp_set_num_threads(threads ? std::max(1, std::atoi(threads)) : 1);
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
