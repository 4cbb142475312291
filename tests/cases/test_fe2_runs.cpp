// The FE² runner (cases/fe2_case.cpp) on a reduced biaxial case: restart from a
// checkpoint equals an uninterrupted run, 1 thread equals 2 threads (same bits), and bad
// input or a failing run stop with a clear message.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "core/h5_file.hpp"
#include "coupling/fe2/rve_preparation.hpp"
#include "coupling/fe2/rve_symmetry.hpp"
#include "dem/dem_state_io.hpp"
#include "dem/packing.hpp"
#include "tests/support/case_run.hpp"

using namespace fdem;
namespace fs = std::filesystem;

namespace {
const std::string kDir = std::string(FDEM_BINARY_DIR) + "/test_out/fe2_runs";

// A small biaxial case: 2 Q8 elements (8 RVEs of 64 bonded disks), 4 load steps.
core::Json small_case() {
  return core::Json::parse(R"({
    "title": "reduced FE2 biaxial",
    "mesh": {"generator": "rectangle", "element": "Q8", "integration": "reduced",
             "lx": 0.02, "ly": 0.01, "nx": 2, "ny": 1},
    "analysis": {"t_end": 1.0},
    "materials": [{"name": "rve", "model": "rve"}],
    "boundary": [
      {"type": "pressure", "set": "left", "value": 1.0e5},
      {"type": "displacement", "set": "right", "component": "x", "value": 0},
      {"type": "displacement", "set": "bottom", "component": "y", "value": 0},
      {"type": "displacement", "set": "top", "component": "y", "function": "ramp", "value": -4e-6, "t_ramp": 1.0}
    ],
    "rve": {
      "source": "generate",
      "generate": {"nx": 8, "ny": 8, "seed": 5, "sigma0": 1.0e5, "bonds": true},
      "contact": {"kn": 1.0e8, "kt": 5.0e7, "friction": 0.5,
                  "bond_normal_strength": 75.0, "bond_shear_strength": 75.0},
      "solve": {"tol_unbalanced": 1e-4}
    },
    "static": {"dt": 0.25, "tol_residual": 1e-4, "tol_displacement": 1e-4},
    "output": {"every": 1, "checkpoint_every": 2, "rve_points": [{"element": 1, "point": 2}]}
  })");
}

// The options of a run of j in kDir/<name> (its case file written there).
cases::RunOptions options(const core::Json& j, const std::string& name, int threads,
                          const std::string& restart = "") {
  const std::string out = kDir + "/" + name;
  auto o = test::write_case(j.dump(2), out + "/case.json", out, threads);
  o.restart = restart;
  return o;
}

int run_on_its_threads(const core::Json& j, const cases::RunOptions& o) {
  omp_set_num_threads(o.threads);
  const int rc = cases::run_fe2_case(j, o);
  omp_set_num_threads(1);
  return rc;
}

int run(const core::Json& j, const std::string& name, int threads,
        const std::string& restart = "") {
  return run_on_its_threads(j, options(j, name, threads, restart));
}

// A restarted run reuses the cached RVE preparation of its own folder: copy it there.
void share_prepared_rve(const std::string& from, const std::string& to) {
  fs::create_directories(kDir + "/" + to);
  for (const auto& e : fs::directory_iterator(kDir + "/" + from))
    if (e.path().filename().string().rfind("rve_prepared_", 0) == 0)
      fs::copy_file(e.path(), kDir + "/" + to + "/" + e.path().filename().string(),
                    fs::copy_options::overwrite_existing);
}

// A series of a run's run.h5 (/series/<key>).
std::vector<double> series(const std::string& name, const std::string& key) {
  core::H5File f(kDir + "/" + name + "/run.h5", core::H5File::Mode::Read);
  return f.read_doubles("/series/" + key);
}

// The RVE material's mean initial tangent (rve.h5 /initial/tangent, Voigt with engineering
// shear) and its isotropic part (lambda from D12, mu from D33 and (D11 - D12) / 2).
Mat3 initial_tangent(const std::string& name) {
  core::H5File f(kDir + "/" + name + "/rve.h5", core::H5File::Mode::Read);
  const auto t = f.read_doubles("/initial/tangent");
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(t.data());
}
Mat3 isotropic_part(const Mat3& D) {
  const double M = 0.5 * (D(0, 0) + D(1, 1)), lambda = 0.5 * (D(0, 1) + D(1, 0));
  const double mu = 0.5 * (0.5 * (M - lambda) + D(2, 2));
  Mat3 I;
  I << lambda + 2 * mu, lambda, 0, lambda, lambda + 2 * mu, 0, 0, 0, mu;
  return I;
}

// Last output's displacement and Gauss-point stress.
std::vector<double> last_fields(const std::string& name) {
  core::H5File f(kDir + "/" + name + "/run.h5", core::H5File::Mode::Read);
  auto ks = f.list("/fields");
  int last = 0;
  for (const auto& k : ks) last = std::max(last, std::stoi(k));
  auto u = f.read_doubles("/fields/" + std::to_string(last) + "/displacement");
  const auto s = f.read_doubles("/fields/" + std::to_string(last) + "/stress");
  u.insert(u.end(), s.begin(), s.end());
  return u;
}
}  // namespace

TEST(Fe2Runs, RestartEqualsUninterruptedRunAndThreadsDoNotMatter) {
  ASSERT_EQ(run(small_case(), "full", 1), 0);
  ASSERT_TRUE(fs::exists(kDir + "/full/checkpoint_2.h5"));
  EXPECT_TRUE(fs::exists(kDir + "/full/checkpoint_last.h5"));  // the end state of a completed run
  ASSERT_TRUE(fs::exists(kDir + "/full/rve.h5"));
  share_prepared_rve("full", "restart");
  ASSERT_EQ(run(small_case(), "restart", 1, kDir + "/full/checkpoint_2.h5"), 0);
  ASSERT_EQ(run(small_case(), "two_threads", 2), 0);
  const auto a = last_fields("full"), b = last_fields("restart"), c = last_fields("two_threads");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  double umax = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << "restart differs at entry " << i;
    EXPECT_EQ(a[i], c[i]) << "2 threads differ at entry " << i;
    umax = std::max(umax, std::abs(a[i]));
  }
  EXPECT_GT(umax, 0.0);  // something happened
}

// Cheaper iterates (loose, warm along the path; docs/theory.md §6): warm starts live
// within a step, so a restart still gives the same bits, and so do 2 threads.
TEST(Fe2Runs, CheaperIteratesRestartBitForBitAndThreadsDoNotMatter) {
  core::Json j = small_case();
  j["rve"]["solve"]["iterate_tolerance"] = 1e-3;
  j["rve"]["solve"]["warm_start"] = "path";
  // The tolerances of the FE² cases: at 1e-4 (force and correction) the stress scatter of
  // iterates relaxed to 1e-3 keeps every iterate above them and the step is cut to dt_min.
  j["static"]["tol_residual"] = 3e-3;
  j["static"]["tol_displacement"] = 1.0;
  ASSERT_EQ(run(j, "iterates", 1), 0);
  share_prepared_rve("iterates", "iterates_restart");
  ASSERT_EQ(run(j, "iterates_restart", 1, kDir + "/iterates/checkpoint_2.h5"), 0);
  ASSERT_EQ(run(j, "iterates_2threads", 2), 0);
  const auto a = last_fields("iterates"), b = last_fields("iterates_restart"),
             c = last_fields("iterates_2threads");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << "restart differs at entry " << i;
    EXPECT_EQ(a[i], c[i]) << "2 threads differ at entry " << i;
  }
}

TEST(Fe2Runs, RestartInItsOwnFolderKeepsTheEarlierOutput) {
  // Continued in its own folder, a restart writes a new run.h5 from its step on; the run it
  // continues keeps its whole history in before_restart_<step>/ (it was overwritten).
  fs::remove_all(kDir + "/own");  // a folder left by an earlier test run
  ASSERT_EQ(run(small_case(), "own", 1), 0);
  const auto times = series("own", "time");
  const auto end = last_fields("own");
  ASSERT_GT(times.size(), 3u);
  ASSERT_EQ(run(small_case(), "own", 1, kDir + "/own/checkpoint_2.h5"), 0);
  EXPECT_EQ(series("own/before_restart_2", "time"), times);
  EXPECT_EQ(last_fields("own/before_restart_2"), end);
  EXPECT_TRUE(fs::exists(kDir + "/own/before_restart_2/run.xmf"));
  EXPECT_TRUE(fs::exists(kDir + "/own/before_restart_2/rve.h5"));
  EXPECT_EQ(last_fields("own"), end);  // the restart's own output: the same end, bit for bit
  EXPECT_LT(series("own", "time").size(), times.size());
  // Once more: the restarted run's output is kept beside the first one.
  ASSERT_EQ(run(small_case(), "own", 1, kDir + "/own/checkpoint_2.h5"), 0);
  EXPECT_EQ(last_fields("own/before_restart_2_2"), end);
}

TEST(Fe2Runs, ContactCohesionWithoutReformingIsPreparedCheckpointedAndRestartsBitForBit) {
  // contact.contact_cohesion_reforms = false: the compacted packing's contacts are marked
  // cohesive (prepared cache and checkpoints carry the flag), a restart gives the same bits,
  // and the response differs from the re-forming cohesion's.
  auto j = small_case();
  j["rve"]["generate"]["bonds"] = false;
  j["rve"]["contact"]["bond_normal_strength"] = 0.0;
  j["rve"]["contact"]["bond_shear_strength"] = 0.0;
  j["rve"]["contact"]["contact_cohesion"] = 75.0;
  auto fixed = j;
  fixed["rve"]["contact"]["contact_cohesion_reforms"] = false;
  ASSERT_EQ(run(fixed, "cohesion_fixed", 1), 0);
  ASSERT_EQ(run(j, "cohesion_reforms", 1), 0);
  {
    core::H5File f(kDir + "/cohesion_fixed/checkpoint_2.h5", core::H5File::Mode::Read);
    const auto hc = f.read_ints("/checkpoint/rve/history_cohesive");
    EXPECT_GT(std::count(hc.begin(), hc.end(), 1),
              100);  // 8 RVEs of 64 disks, ~2 contacts per disk
    core::H5File g(kDir + "/cohesion_reforms/checkpoint_2.h5", core::H5File::Mode::Read);
    const auto hr = g.read_ints("/checkpoint/rve/history_cohesive");
    EXPECT_EQ(std::count(hr.begin(), hr.end(), 1), 0);  // re-forming: no pair is marked
    // The RVE states hold the datasets of the one DEM field list, as a packing does.
    const auto names = f.list("/checkpoint/rve");
    for (const auto& n : dem::dem_state_datasets())
      EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
    EXPECT_EQ(f.read_double_attribute("/checkpoint/rve", "format_version"),
              static_cast<double>(dem::kDemStateFormatVersion));
  }
  share_prepared_rve("cohesion_fixed", "cohesion_fixed_restart");
  ASSERT_EQ(run(fixed, "cohesion_fixed_restart", 1, kDir + "/cohesion_fixed/checkpoint_2.h5"), 0);
  const auto a = last_fields("cohesion_fixed"), b = last_fields("cohesion_fixed_restart"),
             c = last_fields("cohesion_reforms");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  double diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << "restart differs at entry " << i;
    diff = std::max(diff, std::abs(a[i] - c[i]));
  }
  EXPECT_GT(diff, 0.0);  // another material
}

TEST(Fe2Runs, RestartContinuesTheSettleCount) {
  // rve.settle.max_events is an allowance per run: the checkpoint carries the events so
  // far, and a restart starts its count there (before, it started again at 0 and a
  // restarted run could settle more often than the uninterrupted one).
  ASSERT_EQ(run(small_case(), "settle_count", 1), 0);
  const std::string cp = kDir + "/settle_count/checkpoint_2.h5";
  {
    core::H5File f(cp, core::H5File::Mode::ReadWrite);
    ASSERT_EQ(f.read_doubles("/checkpoint/settle_events").at(0), 0.0);
    const std::vector<double> two{2.0};
    f.write("/checkpoint/settle_events", two, {1});  // as if two events had happened
  }
  share_prepared_rve("settle_count", "settle_count_restart");
  ASSERT_EQ(run(small_case(), "settle_count_restart", 1, cp), 0);
  for (double v : series("settle_count_restart", "settle_events")) EXPECT_EQ(v, 2.0);
  core::H5File g(kDir + "/settle_count_restart/checkpoint_last.h5", core::H5File::Mode::Read);
  EXPECT_EQ(g.read_doubles("/checkpoint/settle_events").at(0), 2.0);
}

TEST(Fe2Runs, RandomOrientationsRestartBitForBitAndChangeTheResponse) {
  // rve.orientation "random" with the linear shortcut (the hollow cylinder's setting):
  // each point's image is a fixed draw (written to rve.h5), so a restart and 2 threads give
  // the same bits; the images' fabrics differ, so the response is not that of the RVEs as
  // prepared, but it is the same material: the same isotropic moduli, exactly.
  auto j = small_case();
  j["rve"]["shortcut"] = core::Json::parse(R"({"tolerance": 1e-4})");
  ASSERT_EQ(run(j, "orient_prepared", 1), 0);
  j["rve"]["orientation"] = "random";
  j["rve"]["orientation_seed"] = 3;
  share_prepared_rve("orient_prepared", "orient_random");
  ASSERT_EQ(run(j, "orient_random", 1), 0);
  share_prepared_rve("orient_prepared", "orient_restart");
  ASSERT_EQ(run(j, "orient_restart", 1, kDir + "/orient_random/checkpoint_2.h5"), 0);
  ASSERT_EQ(run(j, "orient_2threads", 2), 0);
  {
    core::H5File f(kDir + "/orient_random/rve.h5", core::H5File::Mode::Read);
    const auto o = f.read_doubles("/initial/orientation");
    ASSERT_EQ(o.size(), 8u);
    for (std::size_t k = 0; k < o.size(); ++k) EXPECT_EQ(o[k], fe2::symmetry_of_point(3, k));
  }
  const auto p = last_fields("orient_prepared"), a = last_fields("orient_random"),
             b = last_fields("orient_restart"), c = last_fields("orient_2threads");
  ASSERT_EQ(a.size(), p.size());
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  double umax = 0, du = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << "restart differs at entry " << i;
    EXPECT_EQ(a[i], c[i]) << "2 threads differ at entry " << i;
  }
  const std::size_t n_u = 2 * 13;  // the displacements of the 13 nodes come first
  for (std::size_t i = 0; i < n_u; ++i) {
    umax = std::max(umax, std::abs(p[i]));
    du = std::max(du, std::abs(a[i] - p[i]));
  }
  // The same material: lambda and mu of the mean initial tangent (rve.h5) are invariants of
  // the square symmetries the images are drawn from, so they equal the prepared RVEs' to
  // round-off. Tightened: the bound on the difference was a fixed 25 %; an image's
  // tangent D_iso + R A R^T differs from D_iso + A by at most 2 |A| (A the anisotropic
  // part, spectral norm), which bounds the relative change of the response to first order
  // by 2 |A| / mu (mu the smallest stiffness of D_iso): 21 % here, measured 8.6 %. The
  // lower bound only says that the images do differ.
  const Mat3 Dp = initial_tangent("orient_prepared"), Dr = initial_tangent("orient_random");
  const Mat3 Ip = isotropic_part(Dp);
  EXPECT_LT((isotropic_part(Dr) - Ip).norm(), 1e-12 * Ip.norm());
  const Mat3 A = 0.5 * (Dp + Dp.transpose()) - Ip;
  const double anisotropy =
      Eigen::SelfAdjointEigenSolver<Mat3>(A).eigenvalues().cwiseAbs().maxCoeff() / Ip(2, 2);
  std::printf(
      "random orientations against all as prepared: displacements differ by %.2e of the largest "
      "(first-order bound 2 |A| / mu = %.2e)\n",
      du / umax, 2 * anisotropy);
  EXPECT_GT(du, 1e-4 * umax);
  EXPECT_LT(du, 2 * anisotropy * umax);
}

TEST(Fe2Runs, SeveralPackingsArePreparedOnceEachAndRestartBitForBit) {
  // rve.generate.packings 3 with random orientations: three cached preparations (seeds 5,
  // 6, 7), each Gauss point's packing the fixed draw (rve.h5 /initial/packing); the
  // 2-thread run prepares its packings in parallel in its own folder and gives the same
  // bits, so does a restart.
  auto j = small_case();
  j["rve"]["generate"]["packings"] = 3;
  j["rve"]["orientation"] = "random";
  j["rve"]["orientation_seed"] = 4;
  fs::remove_all(kDir + "/packings");  // caches of an earlier build (another key) would count
  ASSERT_EQ(run(j, "packings", 1), 0);
  int cached = 0;
  for (const auto& e : fs::directory_iterator(kDir + "/packings"))
    cached += e.path().filename().string().rfind("rve_prepared_", 0) == 0;
  EXPECT_EQ(cached, 3);
  {
    core::H5File f(kDir + "/packings/rve.h5", core::H5File::Mode::Read);
    const auto pk = f.read_doubles("/initial/packing");
    ASSERT_EQ(pk.size(), 8u);
    for (std::size_t k = 0; k < pk.size(); ++k) EXPECT_EQ(pk[k], fe2::packing_of_point(4, k, 3));
  }
  share_prepared_rve("packings", "packings_restart");
  ASSERT_EQ(run(j, "packings_restart", 1, kDir + "/packings/checkpoint_2.h5"), 0);
  fs::remove_all(kDir + "/packings_2threads");
  ASSERT_EQ(run(j, "packings_2threads", 2), 0);
  const auto a = last_fields("packings"), b = last_fields("packings_restart"),
             c = last_fields("packings_2threads");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i], b[i]) << "restart differs at entry " << i;
    EXPECT_EQ(a[i], c[i]) << "2 threads differ at entry " << i;
  }
  // Several packings need a generated RVE.
  auto bad = small_case();
  bad["rve"]["source"] = "lattice";
  bad["rve"]["generate"]["packings"] = 2;
  try {
    run(bad, "packings_bad", 1);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("$.rve.generate.packings"), std::string::npos) << e.what();
  }
}

TEST(Fe2Runs, RestartWithExtrapolatingPredictorAndPerturbationTangent) {
  // The predictor continues the previous increment (saved in the checkpoint) and the
  // perturbation tangent is asked for on demand: a restart still gives the same bits.
  auto j = small_case();
  j["static"]["predictor"] = "extrapolate";
  j["rve"]["tangent"] = "perturbation";
  ASSERT_EQ(run(j, "extrapolate_full", 1), 0);
  share_prepared_rve("extrapolate_full", "extrapolate_restart");
  ASSERT_EQ(run(j, "extrapolate_restart", 1, kDir + "/extrapolate_full/checkpoint_2.h5"), 0);
  const auto a = last_fields("extrapolate_full"), b = last_fields("extrapolate_restart");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a[i], b[i]) << "restart differs at entry " << i;
  // It converged to the same state as the tangent predictor, to the Newton tolerance.
  ASSERT_EQ(run(small_case(), "tangent_predictor", 1), 0);
  const auto c = last_fields("tangent_predictor");
  const std::size_t nu = c.size() / 2;  // compare the displacements (first part)
  double umax = 0, diff = 0;
  for (std::size_t i = 0; i < nu; ++i) {
    umax = std::max(umax, std::abs(c[i]));
    diff = std::max(diff, std::abs(a[i] - c[i]));
  }
  EXPECT_LT(diff, 1e-3 * umax);
}

TEST(Fe2Runs, SecantTangentConvergesInFewerIterationsAndRestartsBitForBit) {
  // A plastic path (frictional packing without bonds, 1 % axial strain in 5 steps): the
  // network operator is an unloading stiffness there, the secant tangent learns the
  // softer response from the step's own solves. Same equilibrium to the Newton tolerance,
  // fewer iterations; its per-step memory starts at each commit and belongs to one Gauss
  // point, so a restart and 2 threads give the same bits.
  auto j = small_case();
  j["rve"]["generate"]["bonds"] = false;
  j["rve"]["solve"]["tol_unbalanced"] = 1e-3;
  j["boundary"][3]["value"] = -1e-4;
  j["static"] = core::Json::parse(R"({"dt": 0.2, "max_iterations": 60, "tol_residual": 3e-3,
                                      "tol_displacement": 1.0, "predictor": "extrapolate"})");
  j["output"]["checkpoint_every"] = 2;
  ASSERT_EQ(run(j, "plastic_network", 1), 0);
  j["rve"]["tangent"] = "secant";
  ASSERT_EQ(run(j, "plastic_secant", 1), 0);
  auto iterations = [](const std::string& name) {
    double n = 0;
    for (double v : series(name, "iterations")) n += v;
    return n;
  };
  const double n_net = iterations("plastic_network"), n_sec = iterations("plastic_secant");
  std::printf(
      "plastic path, 5 steps: %.0f iterations with the network operator, %.0f with the secant "
      "tangent\n",
      n_net, n_sec);
  EXPECT_LT(n_sec, n_net);
  // Both are equilibria: every accepted step met the residual tolerance. They are not the
  // same state: frictional RVEs are path dependent and the two tangents take different
  // step sequences (the secant run cuts steps), and on this plateau the stress barely pins
  // the strain, so nodal displacements may differ by tens of percent (docs/building.md).
  // The macro response is what they share: the mean axial stress at the end agrees within
  // 5 % (a wrong branch, or an unconverged state, is off by far more).
  for (const std::string name : {"plastic_network", "plastic_secant"})
    for (double r : series(name, "residual")) EXPECT_LE(r, 3e-3) << name;
  const double s_net = series("plastic_network", "mean_syy").back(),
               s_sec = series("plastic_secant", "mean_syy").back();
  std::printf("mean axial stress at the end: %.6g Pa (network), %.6g Pa (secant), %.2f %%\n", s_net,
              s_sec, 100 * std::abs(s_sec / s_net - 1));
  EXPECT_NEAR(s_sec / s_net, 1.0, 0.05);
  const auto b = last_fields("plastic_secant");
  share_prepared_rve("plastic_secant", "plastic_secant_restart");
  ASSERT_EQ(run(j, "plastic_secant_restart", 1, kDir + "/plastic_secant/checkpoint_2.h5"), 0);
  const auto c = last_fields("plastic_secant_restart");
  ASSERT_EQ(b.size(), c.size());
  for (std::size_t i = 0; i < b.size(); ++i)
    EXPECT_EQ(b[i], c[i]) << "restart differs at entry " << i;
  // The secant memory is per Gauss point: 2 threads give the same bits.
  ASSERT_EQ(run(j, "plastic_secant_2threads", 2), 0);
  const auto d = last_fields("plastic_secant_2threads");
  ASSERT_EQ(b.size(), d.size());
  for (std::size_t i = 0; i < b.size(); ++i)
    EXPECT_EQ(b[i], d[i]) << "2 threads differ at entry " << i;
}

TEST(Fe2Runs, LinearShortcutKeepsTheEquilibriumWithFewerSolvesAndRestartsBitForBit) {
  // Bonded RVEs, a nearly elastic path with a tight Newton tolerance (several iterations
  // per step): with rve.shortcut the later iterates of a linear point are predicted from
  // the prepared RVE's relaxed stiffness and only the first iterate and the confirmation of
  // the converged one are solved. Same equilibrium to the shortcut's tolerance; the
  // accepted states are real solves, and the predictions' deviation from them is reported.
  auto j = small_case();
  j["static"]["max_iterations"] = 60;
  ASSERT_EQ(run(j, "shortcut_off", 1), 0);
  j["rve"]["shortcut"] = core::Json::parse(R"({"tolerance": 1e-4})");
  ASSERT_EQ(run(j, "shortcut_on", 1), 0);
  auto last = [](const std::string& name, const std::string& key) {
    return series(name, key).back();
  };
  const double solves_off = last("shortcut_off", "rve_solves"),
               solves_on = last("shortcut_on", "rve_solves");
  std::printf(
      "4 steps, 8 RVEs: %.0f solves without the shortcut, %.0f with it (%.0f predictions)\n",
      solves_off, solves_on, last("shortcut_on", "rve_predictions"));
  EXPECT_GT(last("shortcut_on", "rve_predictions"), 0.0);
  EXPECT_LT(solves_on, 0.8 * solves_off);
  for (double e : series("shortcut_on", "rve_shortcut_error")) EXPECT_LE(e, 1e-4 * 10);
  const auto a = last_fields("shortcut_off"), b = last_fields("shortcut_on");
  ASSERT_EQ(a.size(), b.size());
  const std::size_t n_u = 2 * 13;  // the displacements of the 13 nodes come first
  double umax = 0, du = 0, smax = 0, ds = 0;
  for (std::size_t i = 0; i < n_u; ++i) {
    umax = std::max(umax, std::abs(a[i]));
    du = std::max(du, std::abs(a[i] - b[i]));
  }
  for (std::size_t i = n_u; i < a.size(); ++i) {
    smax = std::max(smax, std::abs(a[i]));
    ds = std::max(ds, std::abs(a[i] - b[i]));
  }
  std::printf(
      "shortcut against full solves: displacement %.2e, stress %.2e (relative to the largest)\n",
      du / umax, ds / smax);
  EXPECT_LT(du, 1e-3 * umax);
  EXPECT_LT(ds, 1e-3 * smax);
  // Per-Gauss-point memories reset at each commit: a restart and 2 threads give the same bits.
  share_prepared_rve("shortcut_on", "shortcut_restart");
  ASSERT_EQ(run(j, "shortcut_restart", 1, kDir + "/shortcut_on/checkpoint_2.h5"), 0);
  ASSERT_EQ(run(j, "shortcut_2threads", 2), 0);
  const auto c = last_fields("shortcut_restart"), d = last_fields("shortcut_2threads");
  ASSERT_EQ(b.size(), c.size());
  ASSERT_EQ(b.size(), d.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(b[i], c[i]) << "restart differs at entry " << i;
    EXPECT_EQ(b[i], d[i]) << "2 threads differ at entry " << i;
  }
}

TEST(Fe2Runs, IncrementalDemReferenceHoldsTheLateralStress) {
  // One element, one tiny step; the references (continuous and incremental) of 0.3 %.
  auto j = small_case();
  j["mesh"]["nx"] = 1;
  j["mesh"]["lx"] = 0.01;
  j["analysis"]["t_end"] = 0.25;
  j["output"]["rve_points"] = core::Json::array();
  j["rve"]["dem_reference"] =
      core::Json::parse(R"({"enabled": true, "axial_strain": 0.003, "increment": 0.001,
                                                    "lateral_stress": -1.0e5, "samples": 10})");
  ASSERT_EQ(run(j, "reference", 1), 0);
  core::H5File f(kDir + "/reference/run.h5", core::H5File::Mode::Read);
  const auto eyy = f.read_doubles("/series/dem_inc_eyy"),
             sxx = f.read_doubles("/series/dem_inc_sxx"),
             syy = f.read_doubles("/series/dem_inc_syy");
  ASSERT_EQ(eyy.size(), 4u);  // the start and 3 increments
  for (std::size_t k = 1; k < eyy.size(); ++k) {
    EXPECT_NEAR(eyy[k], -1e-3 * static_cast<double>(k), 1e-12);
    EXPECT_LE(std::abs(sxx[k] + 1e5), 3e-3 * 1e5);
    EXPECT_LT(syy[k], syy[k - 1]);  // compression grows
  }
  EXPECT_FALSE(f.read_doubles("/series/dem_syy").empty());
}

namespace {
// The message of the error of type E the run stops with; "" when it runs through (the
// checks on the message then fail). An error of another type leaves the test (it fails).
template <class E = std::exception>
std::string error_of(const core::Json& j, const std::string& name) {
  return test::error_of<E>(run_on_its_threads, j, options(j, name, 1));
}
}  // namespace

TEST(Fe2Runs, MissingRveFileIsAnInputErrorNamingTheField) {
  auto j = small_case();
  j["rve"].erase("generate");
  j["rve"]["source"] = "file";
  j["rve"]["file"] = "no_such_packing.h5";
  const auto m = error_of<InputError>(j, "bad_missing");
  EXPECT_NE(m.find("$.rve.file"), std::string::npos) << m;
  EXPECT_NE(m.find("does not exist"), std::string::npos) << m;
}

// A checkpoint that cannot be continued is refused before any work: nothing of the RVE
// preparation (minutes on a big case) is written into the run's folder.
TEST(Fe2Runs, BadRestartFileIsRefusedBeforeTheRvesArePrepared) {
  auto two_steps = small_case();
  two_steps["analysis"]["t_end"] = 0.5;
  ASSERT_EQ(run(two_steps, "restart_source", 1), 0);
  const std::string good = kDir + "/restart_source/checkpoint_2.h5";
  ASSERT_TRUE(fs::exists(good));
  const std::string truncated = kDir + "/truncated_checkpoint_2.h5";
  fs::copy_file(good, truncated, fs::copy_options::overwrite_existing);
  fs::resize_file(truncated, fs::file_size(good) / 2);
  auto refused = [](const core::Json& j, const std::string& name, const std::string& restart) {
    fs::remove_all(kDir + "/" + name);
    const auto o = options(j, name, 1, restart);
    const auto r = test::run_catching<InputError>(run_on_its_threads, j, o);
    EXPECT_EQ(r.code, -1) << name << " ran";
    for (const auto& e : fs::directory_iterator(kDir + "/" + name))
      EXPECT_NE(e.path().filename().string().rfind("rve_prepared_", 0), 0u)
          << name << ": " << e.path() << " was prepared before the refusal";
    return r.error;
  };
  std::string m = refused(small_case(), "restart_truncated", truncated);
  EXPECT_HAS(m, "--restart");
  EXPECT_HAS(m, "truncated_checkpoint_2.h5' is not an HDF5 file (or it is truncated or corrupt)");
  // A checkpoint of another mesh (one element of 4 Gauss points; the checkpoint has 8).
  auto other = small_case();
  other["mesh"]["nx"] = 1;
  other["mesh"]["lx"] = 0.01;
  other["output"].erase("rve_points");
  m = refused(other, "restart_other_mesh", good);
  EXPECT_HAS(m, "has 8 Gauss points, the case has 4");
  m = refused(small_case(), "restart_missing", kDir + "/no_such_checkpoint.h5");
  EXPECT_HAS(m, "no_such_checkpoint.h5' does not exist");
  // Not a checkpoint: a case file given as one.
  m = refused(small_case(), "restart_not_hdf5", kDir + "/restart_source/case.json");
  EXPECT_HAS(m, "is not an HDF5 file");
}

TEST(Fe2Runs, NotAPackingAndNotPeriodicAreInputErrors) {
  fs::create_directories(kDir);
  {
    std::ofstream(kDir + "/not_a_packing.h5") << "hello";
    auto j = small_case();
    j["rve"].erase("generate");
    j["rve"]["source"] = "file";
    j["rve"]["file"] = kDir + "/not_a_packing.h5";
    const auto m = error_of(j, "bad_notpacking");
    EXPECT_NE(m.find("$.rve.file"), std::string::npos) << m;
    EXPECT_NE(m.find("not an RVE packing"), std::string::npos) << m;
  }
  {
    dem::DemSystem s;  // an open (non-periodic) packing
    s.particles.add(1, Vec2(0, 0), 1e-3, 1e-3);
    s.particles.add(2, Vec2(3e-3, 0), 1e-3, 1e-3);
    s.law = dem::ContactLaw(dem::ContactParams{1e6, 1e5});
    s.dt = 1e-6;
    s.skin = 1e-4;
    s.prepare();
    dem::save_packing(s, kDir + "/open_packing.h5");
    auto j = small_case();
    j["rve"].erase("generate");
    j["rve"]["source"] = "file";
    j["rve"]["file"] = kDir + "/open_packing.h5";
    const auto m = error_of(j, "bad_open");
    EXPECT_NE(m.find("not a periodic packing"), std::string::npos) << m;
  }
}

TEST(Fe2Runs, NewtonFailureKeepsTheLastConvergedState) {
  auto j = small_case();
  j["boundary"][3]["value"] = -2e-4;  // 2% axial strain in one step ...
  j["static"] = {{"dt", 1.0},
                 {"dt_min", 0.5},
                 {"max_iterations", 1},
                 {"tol_residual", 1e-9},
                 {"tol_displacement", 1e-9}};  // ... with one iteration allowed and no cut
  const auto m = error_of<RunError>(j, "bad_newton");
  EXPECT_NE(m.find("no convergence"), std::string::npos) << m;
  EXPECT_NE(m.find("last converged state"), std::string::npos) << m;
  EXPECT_TRUE(fs::exists(kDir + "/bad_newton/checkpoint_last.h5"));
  core::H5File f(kDir + "/bad_newton/run.h5", core::H5File::Mode::Read);
  EXPECT_EQ(f.read_string_attribute("/meta", "status"), "failed");
}

// The same unreachable tolerance with the fallback accept_unbalanced: the run goes on and
// says, step by step, how many converged RVEs are above tol_unbalanced; a fallback below
// the tolerance is an input error naming the field.
TEST(Fe2Runs, LooseAcceptanceFinishesTheRunAndCountsTheLoosePoints) {
  auto j = small_case();
  j["rve"]["solve"] = {{"tol_unbalanced", 1e-12},
                       {"max_relax_steps", 20},
                       {"check_interval", 10},
                       {"accept_unbalanced", 0.9}};
  j["static"] = {{"dt", 0.25}, {"dt_min", 0.1}, {"tol_residual", 1e-2}, {"tol_displacement", 1.0}};
  ASSERT_EQ(run(j, "loose", 1), 0);
  const auto loose = series("loose", "rve_loose_points");
  const auto umax = series("loose", "rve_max_unbalanced");
  ASSERT_EQ(loose.size(), 5u);  // the initial state and 4 steps
  EXPECT_EQ(loose[0], 0);       // the prepared RVEs are in equilibrium
  EXPECT_EQ(loose.back(), 8);   // every point after a step
  EXPECT_GT(umax.back(), 1e-12);
  EXPECT_LE(umax.back(), 0.9);
  EXPECT_EQ(series("loose", "time").back(), 1.0);
  // The flag is part of the checkpointed state: a restart counts the same points.
  share_prepared_rve("loose", "loose_restart");
  ASSERT_EQ(run(j, "loose_restart", 1, kDir + "/loose/checkpoint_2.h5"), 0);
  EXPECT_EQ(last_fields("loose_restart"), last_fields("loose"));
  const auto again = series("loose_restart", "rve_loose_points");
  ASSERT_FALSE(again.empty());
  EXPECT_EQ(again.front(), loose[2]);  // the restart's first record: the checkpoint's state
  EXPECT_EQ(again.back(), loose.back());
  auto bad = small_case();
  bad["rve"]["solve"] = {{"tol_unbalanced", 1e-3}, {"accept_unbalanced", 1e-4}};
  const auto m = error_of<InputError>(bad, "loose_bad");
  EXPECT_NE(m.find("rve.solve.accept_unbalanced"), std::string::npos) << m;
  EXPECT_NE(m.find(">= tol_unbalanced"), std::string::npos) << m;
}

TEST(Fe2Runs, RveWithoutEquilibriumIsReportedWithItsGaussPoint) {
  auto j = small_case();
  j["rve"]["solve"] = {{"tol_unbalanced", 1e-12}, {"max_relax_steps", 20}, {"check_interval", 10}};
  j["static"] = {{"dt", 0.5}, {"dt_min", 0.3}};
  const auto m = error_of<RunError>(j, "bad_rve");
  EXPECT_NE(m.find("RVE at element 0, Gauss point 0 did not reach equilibrium"), std::string::npos)
      << m;
}
