// `fdem bench surface`: the cost of the surface coupling (docs/theory.md §4) on a large problem:
// a bed of 1e5 disks (dem::generate_lattice, 1000 x 100 square lattice of 1 mm disks, each
// overlapping its 4 neighbours by 0.1 % of the diameter, so every pair is an active contact)
// pressed on a long elastic Q4 slab (500 x 20 elements, fixed bottom) whose whole top (500
// edges) is the interface, every bottom disk overlapping it by 0.1 % of its radius. Prints
// key=value lines: the wall time per coupled step (one FE step = `substeps` DEM steps) and its
// parts, the coupling share, detection on half and full interface length (is it linear?), and
// whether 1 and N threads give the same bits.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "cases/bench_args.hpp"
#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "coupling/surface_coupling.hpp"
#include "dem/packing.hpp"
#include "fem/linear_elastic.hpp"
#include "fem/mesh_generators.hpp"

namespace fdem::cases {
namespace {

struct BenchArgs {
  int threads = 1;
  long steps = 40;  // timed coupled steps
  long warmup = 5;
  bool check_threads = true;
};

void usage() {
  std::puts(
      "usage: fdem bench surface [--threads N] [--steps N] [--warmup N] [--no-thread-check]\n"
      "A bed of 1e5 disks (all in contact) on a 500 x 20 Q4 slab (1e4 elements, 500 interface "
      "edges), surface\n"
      "coupled. Prints key=value lines: step_s (wall time per coupled step) and its parts\n"
      "fe_s, dem_s (each model alone), detect_s and interface_s (coupling timers),\n"
      "coupling_fraction = (detect_s + interface_s) / step_s, detect_s_half (half the bed on\n"
      "half the slab) and detect_ratio_full_over_half, the same for steps with a forced DEM\n"
      "rebuild (CGAL broad phase), identical_1_vs_N_threads.");
}

constexpr int kSubsteps = 4;

// The bed and the slab; `fraction` of the full length (1: 1000 x 100 disks on 500 x 20 Q4).
struct Problem {
  std::unique_ptr<fem::FeModel> model;
  fem::Loads loads;
  std::unique_ptr<fem::ExplicitSolver> fe;
  dem::DemSystem dem;
  std::unique_ptr<coupling::SurfaceCoupling> coupling;

  explicit Problem(double fraction, bool couple = true, bool floor_wall = false) {
    dem::LatticeSpec ls;
    ls.nx = static_cast<int>(1000 * fraction);
    ls.ny = 100;
    ls.radius_min = 1e-3;
    ls.radius_max = 1e-3;
    ls.spacing = 2e-3 * (1 - 1e-3);
    ls.jitter = 0.0;
    ls.origin = Vec2(0, -1e-6 - 0.5 * (ls.spacing - 2e-3));  // bottom centres at y = r - 1e-6
    ls.density = 2500;
    ls.seed = 3;
    const double sp = dem::generate_lattice(dem.particles, ls);
    fem::RectangleSpec rs;
    rs.type = fem::ElementType::Q4;
    rs.origin = Vec2(0, -0.05);
    rs.lx = sp * ls.nx;
    rs.ly = 0.05;
    rs.nx = static_cast<int>(500 * fraction);
    rs.ny = 20;
    fem::Mesh mesh = fem::rectangle_mesh(rs);
    auto mat = std::make_shared<fem::LinearElastic>(1e8, 0.25, 2000, fem::PlaneMode::Strain);
    model = std::make_unique<fem::FeModel>(std::move(mesh), fem::Integration::Default,
                                           std::vector<std::shared_ptr<const fem::Material>>{mat});
    loads.gravity = Vec2(0, -9.81);
    for (int k = 0; k < 2; ++k)
      loads.dirichlet.push_back(
          {model->mesh().node_sets.at("bottom"), k, false, fem::TimeFunction::constant(0.0)});
    fem::ExplicitOptions eo;
    eo.check_dt = false;  // the coupling sets and checks the coupled step
    fe = std::make_unique<fem::ExplicitSolver>(*model, loads, eo);
    dem::ContactParams p;
    p.kn = 1e6;
    p.kt = 5e5;
    p.mu = 0.5;
    p.damping = dem::Damping::Restitution;
    p.restitution = 0.5;
    dem.law = dem::ContactLaw(p);
    dem.wall_law = dem.law;
    dem.gravity = Vec2(0, -9.81);
    dem.skin = 2e-4;
    dem.track_energy = true;
    if (floor_wall) {  // the DEM alone: a rigid floor where the slab top is
      dem::Wall w;
      w.name = "floor";
      w.a = Vec2(0, 0);
      w.b = Vec2(1, 0);
      w.infinite = true;
      dem.walls.push_back(w);
    }
    if (!couple) return;
    coupling::SurfaceCouplingOptions co;
    co.law = p;
    co.substeps = kSubsteps;
    co.dt = 0;  // 0.9 x the smallest stable limit
    coupling = std::make_unique<coupling::SurfaceCoupling>(
        dem, *fe, coupling::make_interface(model->mesh(), "top", "bench surface"), co);
    coupling->prepare();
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

struct Timing {
  double step = 0, detect = 0, interface = 0, fe_dt = 0, dem_dt = 0;
  std::size_t disks = 0, elements = 0, edges = 0, candidates = 0;
  long long broad_phases = 0;  // during the timed steps
  double detect_rebuild = 0;   // detect time of a step whose DEM rebuild forces a broad phase
  long long forced_broad_phases = 0;
};

Timing time_coupled(double fraction, const BenchArgs& a) {
  Problem pb(fraction);
  for (long n = 0; n < a.warmup; ++n) pb.coupling->step();
  const auto t0 = pb.coupling->timers();
  const auto w0 = std::chrono::steady_clock::now();
  for (long n = 0; n < a.steps; ++n) pb.coupling->step();
  Timing t;
  t.step = seconds_since(w0) / a.steps;
  const auto& t1 = pb.coupling->timers();
  t.detect = (t1.detect - t0.detect) / a.steps;
  t.interface = (t1.interface - t0.interface) / a.steps;
  t.fe_dt = pb.fe->dt();
  t.dem_dt = pb.dem.dt;
  t.disks = pb.dem.particles.size();
  t.elements = static_cast<std::size_t>(pb.model->n_elements());
  t.edges = pb.coupling->interface().size();
  t.candidates = pb.coupling->candidates();
  t.broad_phases = t1.broad_phases - t0.broad_phases;
  // Steps with a forced DEM neighbour rebuild: the coupling redoes its CGAL broad phase.
  const auto t2 = pb.coupling->timers();
  constexpr int kForced = 5;
  for (int n = 0; n < kForced; ++n) {
    pb.dem.request_rebuild();
    pb.coupling->step();
  }
  const auto& t3 = pb.coupling->timers();
  t.detect_rebuild = (t3.detect - t2.detect) / kForced;
  t.forced_broad_phases = t3.broad_phases - t2.broad_phases;
  return t;
}

// Each model alone at the coupled time steps: the FE slab without disks, the DEM bed on a
// rigid floor (no coupling hook); seconds per coupled step.
double time_fe_alone(const BenchArgs& a, double dt) {
  Problem pb(1.0, false);
  pb.fe->set_time_step(dt);
  for (long n = 0; n < a.warmup; ++n) pb.fe->step();
  const auto w0 = std::chrono::steady_clock::now();
  for (long n = 0; n < a.steps; ++n) pb.fe->step();
  return seconds_since(w0) / a.steps;
}

double time_dem_alone(const BenchArgs& a, double dt) {
  Problem pb(1.0, false, true);
  pb.dem.dt = dt;
  pb.dem.prepare();
  pb.dem.run(a.warmup * kSubsteps);
  const auto w0 = std::chrono::steady_clock::now();
  pb.dem.run(a.steps * kSubsteps);
  return seconds_since(w0) / a.steps;
}

std::vector<double> short_run(int threads, long steps) {
  omp_set_num_threads(threads);
  Problem pb(1.0);
  for (long n = 0; n < steps; ++n) pb.coupling->step();
  return pb.state();
}

}  // namespace

int bench_surface(int argc, char** argv) {
  BenchArgs a;
  for (int k = 0; k < argc; ++k) {
    const std::string o = argv[k];
    auto integer = [&] { return bench_integer_arg("surface", argc, argv, k); };
    if (o == "--threads")
      a.threads = static_cast<int>(integer());
    else if (o == "--steps")
      a.steps = integer();
    else if (o == "--warmup")
      a.warmup = integer();
    else if (o == "--no-thread-check")
      a.check_threads = false;
    else if (o == "--help" || o == "-h") {
      usage();
      return 0;
    } else
      throw InputError("fdem bench surface: unknown option " + o + " (see --help)");
  }
  if (a.threads < 1 || a.threads > 1024)
    throw InputError("fdem bench surface: --threads must be in [1, 1024]");
  if (a.steps < 1) throw InputError("fdem bench surface: --steps must be >= 1");
  if (a.warmup < 0) throw InputError("fdem bench surface: --warmup must be >= 0");
  omp_set_num_threads(a.threads);
  const Timing full = time_coupled(1.0, a);
  const Timing half = time_coupled(0.5, a);
  const double fe_s = time_fe_alone(a, full.fe_dt);
  const double dem_s = time_dem_alone(a, full.dem_dt);
  std::printf(
      "benchmark=surface_bed_on_slab\nthreads=%d\ndisks=%zu\nelements=%zu\ninterface_edges=%zu\n"
      "substeps=%d\nfe_dt=%.4g\ndem_dt=%.4g\ntimed_steps=%ld\nwarmup_steps=%ld\ncandidates=%"
      "zu\nbroad_phases=%lld\n"
      "step_s=%.4g\nfe_s=%.4g\ndem_s=%.4g\ndetect_s=%.4g\ninterface_s=%.4g\ncoupling_fraction=%."
      "4g\n"
      "half_disks=%zu\nhalf_interface_edges=%zu\nhalf_candidates=%zu\ndetect_s_half=%.4g\n"
      "detect_ratio_full_over_half=%.4g\ninterface_s_half=%.4g\n"
      "forced_broad_phases=%lld\ndetect_s_with_broad_phase=%.4g\ndetect_s_with_broad_phase_half=%."
      "4g\n"
      "broad_phase_ratio_full_over_half=%.4g\n",
      a.threads, full.disks, full.elements, full.edges, kSubsteps, full.fe_dt, full.dem_dt, a.steps,
      a.warmup, full.candidates, full.broad_phases, full.step, fe_s, dem_s, full.detect,
      full.interface, (full.detect + full.interface) / full.step, half.disks, half.edges,
      half.candidates, half.detect, full.detect / half.detect, half.interface,
      full.forced_broad_phases, full.detect_rebuild, half.detect_rebuild,
      full.detect_rebuild / half.detect_rebuild);
  if (a.check_threads) {
    // A short run at 1 thread and at N (2 if N is 1): the final states must be the same bits.
    const int other = a.threads == 1 ? 2 : a.threads;
    const auto s1 = short_run(1, 10), sn = short_run(other, 10);
    const bool same = s1.size() == sn.size() &&
                      std::memcmp(s1.data(), sn.data(), s1.size() * sizeof(double)) == 0;
    std::printf("compared_threads=1,%d\nidentical_1_vs_N_threads=%s\n", other, same ? "yes" : "no");
    if (!same) return 3;
  }
  return 0;
}

}  // namespace fdem::cases
