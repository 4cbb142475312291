// The `fdem` command line: run a case, run a benchmark, print the case-file reference.
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cases/bench_capacity.hpp"
#include "cases/describe.hpp"
#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "core/h5_file.hpp"
#include "core/interrupt.hpp"
#include "core/mpi_context.hpp"

namespace {

const char* kHelp =
    "fdem - coupled FEM x DEM simulator (2D)\n"
    "\n"
    "usage:\n"
    "  fdem run CASE.json [--out DIR] [--threads N] [--restart FILE] [--quiet]\n"
    "      Runs a case file. The kind of run follows from its sections: \"particles\"\n"
    "      (DEM), \"mesh\" (FE), \"coupling\" (FE + DEM surface coupling), \"bridging\"\n"
    "      (FE + DEM bridging zone), \"rve\" (FE2 multiscale). Output: DIR/run.h5\n"
    "      (+ run.xmf for ParaView).\n"
    "  fdem bench dem [--particles 10000|100000] [--threads N]   DEM bed benchmark\n"
    "  fdem bench fem [--threads N]                             FE benchmark\n"
    "  fdem bench surface [--threads N]                         FE-DEM surface coupling\n"
    "  fdem bench bridging [--threads N]                        FE-DEM bridging zone\n"
    "  fdem bench fe2 [--threads N]                             FE2 RVE solves\n"
    "  fdem bench dem|fem|surface|bridging|fe2 --capacity [--threads N] [options]\n"
    "      N (default 2) 1-thread copies at once against one N-thread run: prints the\n"
    "      copies' throughputs, their sum (the capacity) and efficiency_* = N-thread / sum\n"
    "  fdem describe [dem|fem|surface|bridging|fe2|all]   Prints every case-file parameter "
    "(markdown)\n"
    "  fdem --help | fdem run --help | fdem bench --help\n"
    "FE2 runs and `fdem bench fe2` also run on several MPI ranks:\n"
    "  mpirun -np N fdem run CASE.json --threads T   (docs/user_guide.md)\n";

const char* kRunHelp =
    "usage: fdem run CASE.json [--out DIR] [--threads N] [--restart FILE] [--quiet]\n"
    "  --out DIR      output folder (default: out/<case name>); created if missing\n"
    "  --threads N    OpenMP threads (default: 1); results do not depend on N\n"
    "  --restart FILE continue from a checkpoint (checkpoint.h5 of an earlier run of the case;\n"
    "                 checked before any work)\n"
    "  --quiet        no progress lines\n"
    "A case file is JSON with comments; `fdem describe` lists every section and key.\n"
    "Exit codes: 0 done, 1 bad input (nothing run), 2 run failed (output kept valid),\n"
    "130 interrupted (output kept valid).\n";

// The kind of run the case is, from its sections (a "coupling" section wins over "rve").
std::string case_kind(const fdem::core::Json& root, const fdem::cases::RunOptions& o) {
  const std::string kind = root.contains("bridging")    ? "bridging"
                           : root.contains("coupling")  ? "surface"
                           : root.contains("rve")       ? "fe2"
                           : root.contains("mesh")      ? "fem"
                           : root.contains("particles") ? "dem"
                                                        : "";
  if (kind.empty())
    throw fdem::InputError(o.case_path +
                           ": $: a case needs a \"particles\" (DEM) or \"mesh\" (FE) section");
  if (!o.restart.empty() && kind == "bridging")
    throw fdem::InputError("fdem run --restart " + o.restart + ": " + o.case_path +
                           " is a bridging-zone run; those do not continue from a checkpoint yet");
  return kind;
}

int run(int argc, char** argv) {
  using fdem::cases::RunOptions;
  if (argc < 1 || !std::strcmp(argv[0], "--help") || !std::strcmp(argv[0], "-h")) {
    std::fputs(kRunHelp, stdout);
    return argc < 1 ? 1 : 0;
  }
  RunOptions o;
  o.case_path = argv[0];
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) throw fdem::InputError("fdem run: " + a + " needs a value");
      return argv[++k];
    };
    if (a == "--out")
      o.out_dir = next();
    else if (a == "--threads") {
      const std::string v = next();
      try {
        o.threads = std::stoi(v);
      } catch (...) {
        o.threads = 0;
      }
      if (o.threads < 1 || o.threads > 1024)
        throw fdem::InputError("fdem run: --threads must be an integer in [1, 1024], got " + v);
    } else if (a == "--restart")
      o.restart = next();
    else if (a == "--quiet")
      o.progress = false;
    else
      throw fdem::InputError("fdem run: unknown option " + a + " (see fdem run --help)");
  }
  const fdem::core::Json root = fdem::core::load_json_file(o.case_path);
  {
    std::ifstream in(o.case_path);
    std::stringstream b;
    b << in.rdbuf();
    o.case_text = b.str();
  }
  if (!root.is_object()) throw fdem::InputError(o.case_path + ": $: a case file is a JSON object");
  if (o.out_dir.empty())
    o.out_dir = "out/" + std::filesystem::path(o.case_path).parent_path().filename().string();
  const std::string kind = case_kind(root, o);
  if (fdem::core::mpi::size() > 1 && kind != "fe2")
    throw fdem::InputError(o.case_path + " is a " + kind +
                           " run, which runs on one MPI rank (got " +
                           std::to_string(fdem::core::mpi::size()) +
                           "); only FE2 runs (a case with an \"rve\" section) are distributed "
                           "over ranks; start it without mpirun or with mpirun -np 1");
  if (!fdem::core::mpi::root()) o.progress = false;  // rank 0 reports
  omp_set_num_threads(o.threads);
  fdem::core::install_interrupt_handler();
  try {
    if (kind == "surface") return fdem::cases::run_surface_case(root, o);
    if (kind == "bridging") return fdem::cases::run_bridging_case(root, o);
    if (kind == "fe2") return fdem::cases::run_fe2_case(root, o);
    if (kind == "fem") return fdem::cases::run_fem_case(root, o);
    return fdem::cases::run_dem_case(root, o);
  } catch (const nlohmann::json::exception& e) {
    // Only the case file is JSON: a value the section readers let through is still bad input.
    throw fdem::InputError(o.case_path + ": " + e.what());
  }
}

int describe(int argc, char** argv) {
  std::fputs(fdem::cases::describe_cases(argc > 0 ? argv[0] : "all").c_str(), stdout);
  return 0;
}

// The message of an error every rank meets together (bad input, a failed run of the
// replicated FE² solver): printed once, by rank 0.
void report(const char* what, const char* message) {
  if (fdem::core::mpi::root()) std::fprintf(stderr, "fdem: %s: %s\n", what, message);
}

int run_main(int argc, char** argv) {
  try {
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
      std::fputs(kHelp, stdout);
      return argc < 2 ? 1 : 0;
    }
    const std::string cmd = argv[1];
    if (cmd == "run") return run(argc - 2, argv + 2);
    if (cmd == "describe") return describe(argc - 2, argv + 2);
    if (cmd == "bench") {
      const std::string what = argc > 2 ? argv[2] : "--help";
      if (fdem::core::mpi::size() > 1 && what != "fe2")
        throw fdem::InputError("fdem bench " + what + " runs on one MPI rank (got " +
                               std::to_string(fdem::core::mpi::size()) +
                               "); only `fdem bench fe2` is distributed over ranks");
      const bool known = what == "dem" || what == "fem" || what == "surface" ||
                         what == "bridging" || what == "fe2";
      if (known && fdem::cases::wants_capacity(argc - 3, argv + 3))
        return fdem::cases::bench_capacity(what, argc - 3, argv + 3);
      if (what == "dem") return fdem::cases::bench_dem(argc - 3, argv + 3);
      if (what == "fem") return fdem::cases::bench_fem(argc - 3, argv + 3);
      if (what == "surface") return fdem::cases::bench_surface(argc - 3, argv + 3);
      if (what == "bridging") return fdem::cases::bench_bridging(argc - 3, argv + 3);
      if (what == "fe2") return fdem::cases::bench_fe2(argc - 3, argv + 3);
      std::fputs(
          "usage: fdem bench dem|fem|surface|bridging|fe2 [options] [--capacity]   (fdem bench "
          "dem --help)\n",
          stdout);
      return what == "--help" ? 0 : 1;
    }
    std::fprintf(stderr, "fdem: unknown command '%s'\n%s", cmd.c_str(), kHelp);
    return 1;
  } catch (const fdem::InputError& e) {
    report("error", e.what());
    return 1;
  } catch (const fdem::RunError& e) {
    report("run failed", e.what());
    if (fdem::core::H5File::any_close_failed()) {  // a full disk: HDF5's exit handler crashes
      std::fflush(nullptr);
      std::_Exit(2);
    }
    return 2;
  }
}
}  // namespace

int main(int argc, char** argv) {
  const fdem::core::mpi::Session mpi(&argc, &argv);
  try {
    return run_main(argc, argv);
  } catch (const std::exception& e) {
    // Met by one rank only (the others would wait for it at their next collective).
    if (fdem::core::mpi::size() == 1) {
      std::fprintf(stderr, "fdem: error: %s\n", e.what());
      return 2;
    }
    std::fprintf(stderr, "fdem: error on rank %d of %d: %s\n", fdem::core::mpi::rank(),
                 fdem::core::mpi::size(), e.what());
    fdem::core::mpi::abort(2);
  }
}
