// `fdem bench fe2 [--threads N] [--rves M] [--no-cylinder]` (docs/theory.md §8): prints key=value
//   rve_solves_per_s    strain-increment solves of 400-disk RVEs, M RVEs (Gauss points of a
//                       Q8 patch under homogeneous strain) in parallel, with 1 and N threads
//   speedup             solves/s with N threads over 1 thread
//   newton_iteration_s  one Newton iteration (RVE updates + tangent + linear solve) on the
//                       full hollow-cylinder mesh (400 Q8, 1600 RVEs) with N threads
//   newton_linear_solve_s  its macro linear solve (factorization + substitution), the
//                       part every rank repeats (docs/theory.md §11)
//   rve_cost_mean_s, rve_cost_cv, rve_cost_max_over_mean   (1 rank) the wall time of each
//                       cylinder RVE's solves in that iteration: mean, coefficient of
//                       variation, largest over mean
//   exchange_bytes, exchange_s  (R > 1 ranks) one exchange of the cylinder's responses
//                       and trial states (fe2_distribution.hpp): bytes every rank
//                       receives, wall time (mean of 20); allgather_latency_s that of
//                       an allgather of 8 bytes per rank (mean of 200)
//   identical_1_vs_N_threads  yes if every stress has the same bits
// Under `mpirun -np R` (docs/user_guide.md) the RVEs are spread over the R ranks
// (fe2_distribution.hpp), each with N threads: rve_solves_per_s and newton_iteration_s are
// then those of R ranks x N threads, rve_solves_per_s_1_thread of 1 rank x 1 thread, and
// identical_1_vs_N_threads compares 1 x 1 with R x N; rank 0 prints.
// The RVE is the hollow-cylinder case's (cases/fe2_hollow_cylinder), prepared once and
// cached in out/bench_fe2/.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "core/mpi_context.hpp"
#include "coupling/fe2/fe2_distribution.hpp"
#include "coupling/fe2/rve_material.hpp"
#include "coupling/fe2/rve_preparation.hpp"
#include "dem/dem_state_io.hpp"
#include "fem/assembly.hpp"
#include "fem/mesh_generators.hpp"
#include "fem/newton_solver.hpp"

namespace fdem::cases {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The micro parameters of cases/fe2_hollow_cylinder (see its README) but for the bonds:
// the bench keeps its weak ones (0.1 sigma0 d, the case's of an earlier version) so that
// its figures stay comparable across commits (docs/performance.md).
fe2::RveMaterialOptions bench_options(const dem::Particles& p) {
  fe2::RveMaterialOptions o;
  auto& c = o.model.contact;
  c.kn = 1e8;  // kappa = kn / sigma0 = 1000 at sigma0 = 100 kPa
  c.kt = 5e7;
  c.mu = 0.5;
  c.bond_normal_strength = 0.1 * 1e5 * 1.5e-3;  // 0.1 sigma0 d_mean
  c.bond_shear_strength = 0.1 * 1e5 * 1.5e-3;
  dem::DemSystem tmp;
  tmp.particles = p;
  tmp.law = dem::ContactLaw(c);
  o.model.dt = 0.5 * tmp.stable_time_step();
  o.model.skin = 0.4 * 0.5 * fe2::mean_diameter(p);
  o.model.local_damping = 0.5;
  return o;
}

double seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

// One exchange of np points' responses and trial states over the ranks, timed (20 times).
void bench_exchange(const fe2::Fe2Distribution& dist, int np, bool root) {
  std::vector<fem::MaterialResponse> responses(np);
  std::vector<fem::MaterialState> trial(np);
  constexpr int kTimes = 20;
  core::mpi::barrier();
  const auto t0 = Clock::now();
  for (int i = 0; i < kTimes; ++i) dist.exchange(responses, trial, true);
  const double t = seconds(t0) / kTimes;
  // The latency: an allgather of 8 bytes per rank.
  const char word[8] = {};
  core::mpi::barrier();
  const auto t1 = Clock::now();
  for (int i = 0; i < 10 * kTimes; ++i) core::mpi::allgather(word);
  const double lat = seconds(t1) / (10 * kTimes);
  if (root)
    std::printf("exchange_bytes=%lld\nexchange_s=%.4g\nallgather_latency_s=%.4g\n",
                static_cast<long long>(dist.last_exchange_bytes()), t, lat);
}

}  // namespace

int bench_fe2(int argc, char** argv) {
  int threads = 2, rves = 32;
  bool cylinder = true;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc)
      threads = std::stoi(argv[++i]);
    else if (a == "--rves" && i + 1 < argc)
      rves = std::stoi(argv[++i]);
    else if (a == "--no-cylinder")
      cylinder = false;
    else
      throw InputError("fdem bench fe2: unknown option " + a +
                       " (--threads N, --rves M, --no-cylinder)");
  }
  if (threads < 1 || rves < 4) throw InputError("fdem bench fe2: --threads >= 1 and --rves >= 4");
  // --- the RVE: 400 disks, compacted to 100 kPa, mu = 0.5, bonded ---
  const bool root = core::mpi::root();
  const int ranks = core::mpi::size();
  fs::create_directories("out/bench_fe2");
  const std::string cache =
      "out/bench_fe2/rve_400_v" + std::to_string(dem::kDemStateFormatVersion) + ".h5";
  fe2::RandomRveSpec spec;
  spec.nx = spec.ny = 20;
  spec.sigma0 = 1e5;
  spec.friction = 0.5;
  spec.bonds = true;
  spec.seed = 3;
  dem::Particles probe;
  probe.add(1, Vec2(0, 0), spec.radius_min, dem::disk_mass(spec.density, spec.radius_min));
  fe2::RveMaterialOptions opt = bench_options(probe);
  opt.model.skin = 0.4 * 0.5 * (spec.radius_min + spec.radius_max);
  core::mpi::on_root([&] {
    if (fs::exists(cache)) return;
    std::fprintf(stderr, "preparing a 400-disk RVE -> %s\n", cache.c_str());
    auto s = fe2::prepare_random_rve(spec, opt.model);
    dem::save_packing(s, cache);
  });
  auto rve = fe2::load_rve_file(cache, opt.model, cache);
  const auto snap = fe2::initial_snapshot(rve, 1e-4, 200000);
  if (root) std::printf("disks=%zu\nranks=%d\n", snap.particles.size(), ranks);

  // --- RVE solves: a Q8 patch under a homogeneous strain increment ---
  // nt threads, on every rank (spread) or on rank 0 alone.
  auto solves = [&](int nt, std::vector<fem::Vec4>& stress, bool spread) {
    omp_set_num_threads(nt);
    auto mat = std::make_shared<fe2::RveMaterial>(snap, opt);
    fem::RectangleSpec rs;
    rs.type = fem::ElementType::Q8;
    rs.nx = rves / 4;
    rs.ny = 1;
    fem::FeModel model(fem::rectangle_mesh(rs), fem::Integration::Reduced, {mat});
    std::vector<fem::MaterialState> conv(model.n_points()), trial(model.n_points());
    mat->attach(model, conv);
    std::unique_ptr<fe2::Fe2Distribution> dist;
    if (spread && ranks > 1) dist = std::make_unique<fe2::Fe2Distribution>(*mat, model);
    std::vector<double> du(model.n_dofs()), f(model.n_dofs());
    for (int n = 0; n < model.n_nodes(); ++n) {  // eps_xx = 3e-5, eps_yy = -1e-4
      du[2 * n] = 3e-5 * model.mesh().nodes[n].x();
      du[2 * n + 1] = -1e-4 * model.mesh().nodes[n].y();
    }
    std::vector<Mat3> tangents(model.n_points());
    fem::ElementBuffer buf;
    if (spread) core::mpi::barrier();
    const auto t0 = Clock::now();
    const int failed = fem::internal_force(model, du, conv, trial, f, buf, tangents);
    const double t = seconds(t0);
    stress.clear();
    for (const auto& s : trial) stress.push_back(s.stress);
    if (failed && root) std::printf("failed_rves=%d\n", failed);
    return model.n_points() / t;
  };
  std::vector<fem::Vec4> s1, sn;
  const double r1 = root ? solves(1, s1, false) : 0;  // 1 rank x 1 thread
  const double rn = solves(threads, sn, true);
  bool same = s1.size() == sn.size();
  for (std::size_t k = 0; same && k < s1.size(); ++k) same = s1[k] == sn[k];
  if (root)
    std::printf(
        "rves=%d\nthreads=%d\nrve_solves_per_s_1_thread=%.4g\nrve_solves_per_s=%.4g\nspeedup=%."
        "3f\n",
        rves, threads, r1, rn, rn / r1);

  // --- one Newton iteration on the full hollow-cylinder mesh ---
  if (cylinder) {
    omp_set_num_threads(threads);
    auto mat = std::make_shared<fe2::RveMaterial>(snap, opt);
    fem::AnnulusSpec as;
    as.type = fem::ElementType::Q8;
    as.r_inner = 0.007;
    as.r_outer = 0.043;
    as.n_radial = 25;
    as.n_angular = 16;
    as.grading = 5.71;  // the case file's mesh
    fem::FeModel model(fem::quarter_annulus_mesh(as), fem::Integration::Reduced, {mat});
    fem::Loads loads;
    const auto& m = model.mesh();
    loads.dirichlet.push_back({m.node_sets.at("bottom"), 1, false, fem::TimeFunction::constant(0)});
    loads.dirichlet.push_back({m.node_sets.at("left"), 0, false, fem::TimeFunction::constant(0)});
    fem::EdgeLoad pin, pout;
    pin.edges = m.edge_sets.at("inner");
    pin.scale = fem::TimeFunction::table({0, 1}, {1e5, 0.95e5});  // internal pressure lowered by 5%
    pout.edges = m.edge_sets.at("outer");
    pout.scale = fem::TimeFunction::constant(1e5);
    loads.edge_loads = {pin, pout};
    fem::NewtonOptions no;
    no.dt = 1;
    no.max_iterations = 1;  // exactly one iteration after the predictor: then the step is cut
    no.dt_min = 0.99;
    fem::NewtonSolver solver(model, loads, no);
    mat->attach(model, solver.initial_states());
    std::unique_ptr<fe2::Fe2Distribution> dist;
    if (ranks > 1) dist = std::make_unique<fe2::Fe2Distribution>(*mat, model);
    core::mpi::barrier();
    const auto t0 = Clock::now();
    const auto before = mat->solves();
    try {
      solver.step();
    } catch (const RunError&) {
      // expected: one iteration is not convergence; the timing is what we want
    }
    const double t = seconds(t0);
    const auto n = core::mpi::sum(mat->solves() - before);  // each rank counts its own
    if (root)
      std::printf(
          "cylinder_rves=%d\ncylinder_rve_solves=%lld\nnewton_iteration_s=%.4g\n"
          "newton_linear_solve_s=%.4g\n",
          model.n_points(), static_cast<long long>(n), t, solver.last_solve_seconds());
    if (dist) {
      bench_exchange(*dist, model.n_points(), root);
    } else {
      double sum = 0, sq = 0, mx = 0;
      for (int k = 0; k < model.n_points(); ++k) {
        sum += mat->cost(k);
        sq += mat->cost(k) * mat->cost(k);
        mx = std::max(mx, mat->cost(k));
      }
      const double mean = sum / model.n_points();
      std::printf("rve_cost_mean_s=%.4g\nrve_cost_cv=%.4g\nrve_cost_max_over_mean=%.4g\n", mean,
                  std::sqrt(std::max(0.0, sq / model.n_points() - mean * mean)) / mean, mx / mean);
    }
  }
  if (root) std::printf("identical_1_vs_N_threads=%s\n", same ? "yes" : "no");
  return 0;
}

}  // namespace fdem::cases
