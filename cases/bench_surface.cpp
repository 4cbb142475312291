// placeholder, replaced below
#include "cases/run_options.hpp"
namespace fdem::cases {
int bench_surface(int, char**) { return 1; }
}  // namespace fdem::cases
