// `fdem bench dem`: the settled-bed benchmark (cases/bench_data/README.md), the same work
// LAMMPS gran/hooke/history does on it.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "cases/bench_args.hpp"
#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "dem/dem_system.hpp"

#ifndef FDEM_SOURCE_DIR
#define FDEM_SOURCE_DIR "."
#endif

namespace fdem::cases {
namespace {

struct BenchArgs {
  int particles = 10000;
  int threads = 1;
  long steps = -1;  // timed steps; default from the benchmark definition
  long warmup = 1000;
  bool check_threads = true;
  std::string data = std::string(FDEM_SOURCE_DIR) + "/cases/bench_data/dem_bed_settled_10k.xyr";
};

void usage() {
  std::puts(
      "usage: fdem bench dem [--particles 10000|100000] [--threads N] [--steps N]\n"
      "                      [--warmup N] [--no-thread-check] [--data FILE]\n"
      "Runs the settled-bed benchmark (cases/bench_data/README.md) and prints key=value\n"
      "lines: particle_steps_per_s, threads, and whether 1 and N threads give the same\n"
      "final state (identical_1_vs_N_threads).");
}

dem::DemSystem make_bed(const BenchArgs& a) {
  std::ifstream in(a.data);
  if (!in) throw InputError(a.data + ": cannot open the benchmark bed");
  dem::DemSystem s;
  std::string line;
  std::vector<double> rows;
  double w = 0.25;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double id, x, y, r, m, vx, vy, om;
    if (!(ls >> id >> x >> y >> r >> m >> vx >> vy >> om))
      throw InputError(a.data + ": malformed line: " + line);
    rows.insert(rows.end(), {id, x, y, r, m, vx, vy, om});
  }
  const int copies = a.particles / 10000;
  for (int c = 0; c < copies; ++c)
    for (std::size_t k = 0; k < rows.size(); k += 8)
      s.particles.add(static_cast<std::int64_t>(rows[k]) + c * 10000,
                      Vec2(rows[k + 1] + c * w, rows[k + 2]), rows[k + 3], rows[k + 4],
                      Vec2(rows[k + 5], rows[k + 6]), rows[k + 7]);
  s.boundary = dem::Boundary::PeriodicX;
  s.cell.h = Mat2::Identity() * (w * copies);
  dem::ContactParams p;
  p.kn = 1.0e6;
  p.kt = 5.0e5;
  p.mu = 0.5;
  p.damping = dem::Damping::MassProportional;
  p.gamma_n = 7000;
  p.gamma_t = 3500;
  p.no_tension = false;  // F_n is not clipped at zero in the benchmark
  s.law = dem::ContactLaw(p);
  s.wall_law = dem::ContactLaw(p);
  dem::Wall floor;
  floor.name = "floor";
  floor.a = Vec2(0, 0);
  floor.b = Vec2(1, 0);
  floor.infinite = true;
  s.walls.push_back(floor);
  s.gravity = Vec2(0, -9.81);
  s.dt = 4.0e-6;
  s.skin = 2.0e-4;
  s.track_energy = false;
  return s;
}

struct Result {
  double rate;
  std::vector<double> state;  // positions and velocities in id order
  long rebuilds;
};

Result run_once(const BenchArgs& a, int threads, long steps) {
  omp_set_num_threads(threads);
  dem::DemSystem s = make_bed(a);
  s.prepare();
  s.run(a.warmup);
  const auto t0 = std::chrono::steady_clock::now();
  s.run(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Result r;
  r.rate = static_cast<double>(s.particles.size()) * steps / wall;
  r.rebuilds = s.rebuilds();
  const auto& p = s.particles;
  r.state.resize(p.size() * 5);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = static_cast<std::size_t>(p.id[i] - 1) * 5;
    r.state[k] = p.x[i];
    r.state[k + 1] = p.y[i];
    r.state[k + 2] = p.vx[i];
    r.state[k + 3] = p.vy[i];
    r.state[k + 4] = p.omega[i];
  }
  return r;
}

}  // namespace

int bench_dem(int argc, char** argv) {
  BenchArgs a;
  for (int k = 0; k < argc; ++k) {
    const std::string o = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) throw InputError("fdem bench dem: " + o + " needs a value");
      return argv[++k];
    };
    auto integer = [&](const std::string& v) { return bench_integer("dem", o, v); };
    if (o == "--particles")
      a.particles = static_cast<int>(integer(next()));
    else if (o == "--threads")
      a.threads = static_cast<int>(integer(next()));
    else if (o == "--steps")
      a.steps = integer(next());
    else if (o == "--warmup")
      a.warmup = integer(next());
    else if (o == "--data")
      a.data = next();
    else if (o == "--no-thread-check")
      a.check_threads = false;
    else if (o == "--help" || o == "-h") {
      usage();
      return 0;
    } else
      throw InputError("fdem bench dem: unknown option " + o + " (see --help)");
  }
  if (a.particles != 10000 && a.particles != 100000)
    throw InputError("fdem bench dem: --particles must be 10000 or 100000");
  if (a.threads < 1 || a.threads > 1024)
    throw InputError("fdem bench dem: --threads must be in [1, 1024]");
  if (a.warmup < 0) throw InputError("fdem bench dem: --warmup must be >= 0");
  const long steps = a.steps > 0 ? a.steps : (a.particles == 10000 ? 10000 : 3000);
  const Result r = run_once(a, a.threads, steps);
  std::printf(
      "benchmark=dem_bed\nparticles=%d\nthreads=%d\ntimed_steps=%ld\nwarmup_steps=%ld\n"
      "rebuilds=%ld\nparticle_steps_per_s=%.4g\n",
      a.particles, a.threads, steps, a.warmup, r.rebuilds, r.rate);
  if (a.check_threads) {
    // Same run at 1 thread (or 2 if N was 1): the final states must be the same bits.
    const int other = a.threads == 1 ? 2 : 1;
    const Result q = run_once(a, other, steps);
    const bool same =
        std::memcmp(r.state.data(), q.state.data(), r.state.size() * sizeof(double)) == 0;
    std::printf("compared_threads=%d\nidentical_1_vs_N_threads=%s\n", other, same ? "yes" : "no");
    if (!same) return 3;
  }
  return 0;
}

}  // namespace fdem::cases
