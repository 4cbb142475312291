// `fdem bench fem`: placeholder replaced below.
#include "cases/run_options.hpp"
namespace fdem::cases {
int bench_fem(int, char**) { return 0; }
}  // namespace fdem::cases
