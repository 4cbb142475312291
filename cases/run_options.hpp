#pragma once
// What `fdem run` hands to the runner of a case kind (DEM, FE, coupled, FE²).
#include <string>

#include "core/params.hpp"

namespace fdem::cases {

struct RunOptions {
  std::string case_path;  // the case file, as given (named in every error message)
  std::string case_text;  // its text, stored in /meta of the output
  std::string out_dir;    // created if missing; holds run.h5, run.xmf and plots
  int threads = 1;
  std::string restart;  // checkpoint file to continue from, empty otherwise
  bool progress = true;
};

// Each returns the process exit code (0 success). Bad input throws fdem::InputError before
// any output is written; a run that fails throws fdem::RunError after closing its output.
int run_dem_case(const core::Json& root, const RunOptions& opts);
int run_fem_case(const core::Json& root, const RunOptions& opts);
int run_surface_case(const core::Json& root, const RunOptions& opts);   // FE + DEM, explicit
int run_fe2_case(const core::Json& root, const RunOptions& opts);       // FE² multiscale
int run_bridging_case(const core::Json& root, const RunOptions& opts);  // FE + DEM, overlapping

// `fdem bench dem|fem ...`: argv holds the arguments after the bench name.
int bench_dem(int argc, char** argv);
int bench_fem(int argc, char** argv);
int bench_surface(int argc, char** argv);
int bench_bridging(int argc, char** argv);  // bridging zone (docs/theory.md §5)
int bench_fe2(int argc, char** argv);

// `fdem describe`: appends the parameter reference of a case kind (markdown).
std::string describe_dem_case();
std::string describe_fem_case();
std::string describe_surface_case();
std::string describe_bridging_case();
std::string describe_fe2_case();

}  // namespace fdem::cases
