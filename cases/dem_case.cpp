#include "cases/run_options.hpp"
namespace fdem::cases {
int run_dem_case(const core::Json&, const RunOptions&) { return 1; }
std::string describe_dem_case() { return ""; }
}
