// `fdem bench bridging`: the cost of the bridging-zone coupling (docs/theory.md §5) on a large
// problem: a bonded hexagonal lattice of 1e5 disks (the `hexagonal` source's columns, 100
// rows, radius 5 mm) whose first 1e4 disks lie in a bridging zone 0.9 m wide, overlapping a
// Q4 mesh of 100 x 100 elements (h = 1 cm); cubic weights, particle tie (the nodal tie's
// matrix is singular with as many nodes as disks in the zone), the FE
// strip's continuum of the lattice (bridging.match_strip). The FE starts with a smooth axial
// velocity field, the disks at rest, so that the tie has work from the first step. Prints
// key=value lines: step_s (wall time per coupled step), constraint_s (map building,
// factorization, multiplier solves and corrections per step), constraint_fraction and
// whether 1 and N threads give the same bits.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "cases/bench_args.hpp"
#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "coupling/bridging/bridging_coupling.hpp"
#include "dem/lattice_strip.hpp"
#include "fem/linear_elastic.hpp"
#include "fem/mesh_generators.hpp"

namespace fdem::cases {
namespace {

struct BenchArgs {
  int threads = 1;
  long steps = 20;  // timed coupled steps
  long warmup = 3;
  bool check_threads = true;
};

void usage() {
  std::puts(
      "usage: fdem bench bridging [--threads N] [--steps N] [--warmup N] [--no-thread-check]\n"
      "A bonded hexagonal lattice of 1e5 disks, 1e4 of them in a bridging zone over a 100 x 100 "
      "Q4 mesh\n"
      "(cubic weights, particle tie). Prints key=value lines: step_s (wall time per "
      "coupled\n"
      "step), constraint_s (map, factorization, multiplier solve and correction per step),\n"
      "constraint_fraction = constraint_s / step_s, identical_1_vs_N_threads.");
}

constexpr double kR = 0.005, kKn = 1e6, kRho = 2500;
constexpr int kRows = 100, kColumns = 1006;  // 100,097 disks

struct Problem {
  std::unique_ptr<fem::FeModel> model;
  fem::Loads loads;
  std::unique_ptr<fem::ExplicitSolver> fe;
  dem::DemSystem dem;
  std::unique_ptr<bridging::BridgingCoupling> coupling;

  Problem() {
    const double s3 = std::sqrt(3.0), H = (2 * kRows - 1) * kR, x_zone = 0.1, x_fe = 1.0;
    const double m = dem::disk_mass(kRho, kR);
    std::int64_t id = 1;
    for (int c = 0; c < kColumns; ++c)  // as the `hexagonal` source, from x = x_zone + r / 2
      for (int k = 0; k < (c % 2 == 0 ? kRows : kRows - 1); ++k)
        dem.particles.add(
            id++, Vec2(x_zone + 0.5 * kR + c * s3 * kR, 0.5 * kR + kR * (c % 2) + 2 * kR * k), kR,
            m);
    const auto eq = dem::hexagonal_strip_continuum({kKn, 0, kR, kRho}, kRows, H);
    fem::RectangleSpec rs;
    rs.type = fem::ElementType::Q4;
    rs.lx = x_fe;
    rs.ly = H;
    rs.nx = 100;
    rs.ny = 100;
    auto mat = std::make_shared<fem::LinearElastic>(eq.young, eq.poisson, eq.density,
                                                    fem::PlaneMode::Strain);
    model = std::make_unique<fem::FeModel>(fem::rectangle_mesh(rs), fem::Integration::Default,
                                           std::vector<std::shared_ptr<const fem::Material>>{mat});
    bridging::BridgingZone zone;
    zone.profile = bridging::WeightProfile::Cubic;
    zone.where = "bench bridging";
    zone.bands.push_back(bridging::box_band({x_zone, 0}, {x_fe, H}, bridging::BoxSide::Left));
    bridging::weight_fe_model(*model, zone);
    fem::ExplicitOptions eo;
    eo.check_dt = false;  // the coupling sets and checks the coupled step
    fe = std::make_unique<fem::ExplicitSolver>(*model, loads, eo);
    const auto& X = model->mesh().nodes;
    std::vector<double> v(2 * X.size(), 0.0);
    for (std::size_t a = 0; a < X.size(); ++a) v[2 * a] = 1e-3 * std::sin(kPi * X[a].x() / x_fe);
    fe->set_velocity(v);
    dem::ContactParams p;
    p.kn = kKn;
    p.kt = 0;
    p.bond_normal_strength = p.bond_shear_strength = 1e30;
    dem.law = dem::ContactLaw(p);
    dem.skin = 0.2 * kR;
    dem.track_energy = false;
    bridging::BridgingOptions bo;
    bo.constraint = bridging::ConstraintKind::Particle;
    bo.track_energy = false;
    coupling = std::make_unique<bridging::BridgingCoupling>(dem, *fe, zone, bo);
    coupling->prepare();
    dem.bond_contacts(1e-6);
    dem.refresh_forces();
  }

  // Positions and velocities of the disks in id order, then the FE displacements.
  std::vector<double> state() const {
    const auto& P = dem.particles;
    std::vector<double> s(4 * P.size());
    for (std::size_t i = 0; i < P.size(); ++i) {
      const auto k = static_cast<std::size_t>(P.id[i] - 1) * 4;
      s[k] = P.x[i];
      s[k + 1] = P.y[i];
      s[k + 2] = P.vx[i];
      s[k + 3] = P.vy[i];
    }
    const auto u = fe->displacement();
    s.insert(s.end(), u.begin(), u.end());
    return s;
  }
};

std::vector<double> short_run(int threads, long steps) {
  omp_set_num_threads(threads);
  Problem pb;
  for (long n = 0; n < steps; ++n) pb.coupling->step();
  return pb.state();
}

}  // namespace

int bench_bridging(int argc, char** argv) {
  BenchArgs a;
  for (int k = 0; k < argc; ++k) {
    const std::string o = argv[k];
    if (o == "--threads")
      a.threads = static_cast<int>(bench_integer_arg("bridging", argc, argv, k));
    else if (o == "--steps")
      a.steps = bench_integer_arg("bridging", argc, argv, k);
    else if (o == "--warmup")
      a.warmup = bench_integer_arg("bridging", argc, argv, k);
    else if (o == "--no-thread-check")
      a.check_threads = false;
    else if (o == "--help" || o == "-h") {
      usage();
      return 0;
    } else
      throw InputError("fdem bench bridging: unknown option " + o + " (see --help)");
  }
  if (a.threads < 1 || a.threads > 1024)
    throw InputError("fdem bench bridging: --threads must be in [1, 1024]");
  if (a.steps < 1) throw InputError("fdem bench bridging: --steps must be >= 1");
  if (a.warmup < 0) throw InputError("fdem bench bridging: --warmup must be >= 0");
  omp_set_num_threads(a.threads);
  const auto s0 = std::chrono::steady_clock::now();
  Problem pb;
  const double setup_s = seconds_since(s0);
  for (long n = 0; n < a.warmup; ++n) pb.coupling->step();
  const auto t0 = pb.coupling->timers();
  const auto w0 = std::chrono::steady_clock::now();
  for (long n = 0; n < a.steps; ++n) pb.coupling->step();
  const double step_s = seconds_since(w0) / a.steps;
  const auto& t1 = pb.coupling->timers();
  const double solve_s = (t1.constraint - t0.constraint) / a.steps;
  const double map_s = (t1.factorize - t0.factorize) / a.steps;
  std::printf(
      "benchmark=bridging_lattice_strip\nthreads=%d\nconstraint=particle\ndisks=%zu\n"
      "zone_disks=%zu\n"
      "elements=%d\ndt=%.4g\ntimed_steps=%ld\nwarmup_steps=%ld\nsetup_s=%.4g\nremaps=%lld\n"
      "step_s=%.4g\nconstraint_s=%.4g\nconstraint_solve_s=%.4g\nconstraint_map_s=%.4g\n"
      "constraint_fraction=%.4g\n",
      a.threads, pb.dem.particles.size(), pb.coupling->zone_disks().size(), pb.model->n_elements(),
      pb.coupling->dt(), a.steps, a.warmup, setup_s, static_cast<long long>(pb.coupling->remaps()),
      step_s, solve_s + map_s, solve_s, map_s, (solve_s + map_s) / step_s);
  if (a.check_threads) {
    // A short run at 1 thread and at N (2 if N is 1): the final states must be the same bits.
    const int other = a.threads == 1 ? 2 : a.threads;
    const auto s1 = short_run(1, 5), sn = short_run(other, 5);
    const bool same = s1.size() == sn.size() &&
                      std::memcmp(s1.data(), sn.data(), s1.size() * sizeof(double)) == 0;
    std::printf("compared_threads=1,%d\nidentical_1_vs_N_threads=%s\n", other, same ? "yes" : "no");
    if (!same) return 3;
  }
  return 0;
}

}  // namespace fdem::cases
