// Stagnation cut of the quasi-static Newton solver (NewtonOptions::stagnation_iterations):
// a step whose residual wanders without improving is cut after that many iterations
// instead of max_iterations, and steps that converge are untouched (same bits). The noise
// floor (NewtonOptions::accept_residual) accepts such a step when its residual is small
// enough, and the total-form residual of the next step corrects what was left.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "fem/linear_elastic.hpp"
#include "fem/mesh_generators.hpp"
#include "fem/mohr_coulomb.hpp"
#include "fem/newton_solver.hpp"

using namespace fdem;
using namespace fdem::fem;

namespace {
// Linear elastic with a stress error that jumps at every evaluation: A E |de|^2 / 1e-4 times
// a pseudo-random number in [-1, 1], a new one each time a Gauss point is updated. Like an
// RVE at a metastable state, the response is discontinuous at the scale of a Newton
// correction (even one of round-off size), so Newton cannot converge on it unless the step
// is small enough for the jump to sit under the tolerance (relative to the stress, the
// jump grows with the step |de|). The numbers are drawn from the point (its slot, set by
// number_points) and its count of updates, the same in every build; numbers drawn from the
// bits of de differed between builds (optimisation, FMA contraction, sanitizers change the
// last bits) and so did the outcome of these tests.
class JumpyElastic final : public Material {
 public:
  static constexpr std::size_t kMaxPoints = 64;
  JumpyElastic(double E, double amplitude)
      : real_(E, 0.3, 1.0), E_(E), a_(amplitude), draws_(kMaxPoints, 0) {}
  std::string name() const override { return "jumpy elastic"; }
  MaterialResponse update(const Mat2& dH, const MaterialState& converged, MaterialState& trial,
                          bool want_tangent) const override {
    ++updates;
    MaterialResponse r = real_.update(dH, converged, trial, want_tangent);
    const Vec3 e = strain_increment(dH);
    // A point is updated by one thread at a time: its counter is its own.
    const auto k = static_cast<std::size_t>(converged.slot);
    if (k >= draws_.size()) throw std::logic_error("JumpyElastic: points not numbered");
    std::uint64_t h = (static_cast<std::uint64_t>(k) << 40 ^ draws_[k]++) + 0x9E3779B97F4A7C15ull;
    h = (h ^ h >> 30) * 0xBF58476D1CE4E5B9ull;  // splitmix64
    h = (h ^ h >> 27) * 0x94D049BB133111EBull;
    h ^= h >> 31;
    const double u = static_cast<double>(h >> 11) * 0x1.0p-53 * 2 - 1;
    const double jump = a_ * E_ * e.squaredNorm() / 1e-4 * u;
    r.stress[0] += jump;
    r.stress[1] += jump;
    trial.stress[0] += jump;
    trial.stress[1] += jump;
    return r;
  }
  Mat3 elastic_tangent() const override { return real_.elastic_tangent(); }
  double density() const override { return 1.0; }
  double wave_modulus() const override { return real_.wave_modulus(); }
  mutable std::atomic<long> updates{0};

 private:
  LinearElastic real_;
  double E_, a_;
  mutable std::vector<std::uint64_t> draws_;  // updates so far, per point
};

// Gives each Gauss point of a solver its index as slot (JumpyElastic's key).
void number_points(NewtonSolver& s) {
  auto states = s.initial_states();
  for (std::size_t k = 0; k < states.size(); ++k) states[k].slot = static_cast<std::int64_t>(k);
}

// A 1 x 1 block on rollers (bottom, left), top pushed down by 1e-3 in pseudo-time 1.
struct Block {
  std::unique_ptr<FeModel> model;
  Loads loads;
  explicit Block(std::shared_ptr<const Material> mat) {
    RectangleSpec rs;
    rs.type = ElementType::Q4;
    rs.lx = 1;
    rs.ly = 1;
    rs.nx = 2;
    rs.ny = 2;
    model = std::make_unique<FeModel>(rectangle_mesh(rs), Integration::Full,
                                      std::vector<std::shared_ptr<const Material>>{std::move(mat)});
    const Mesh& m = model->mesh();
    loads.dirichlet.push_back({m.node_sets.at("bottom"), 1, false, TimeFunction::constant(0)});
    loads.dirichlet.push_back({m.node_sets.at("left"), 0, false, TimeFunction::constant(0)});
    loads.dirichlet.push_back({m.node_sets.at("top"), 1, false, TimeFunction::ramp(-1e-3, 1.0)});
  }
};

struct RunCount {
  long updates = 0;
  int stagnation_cuts = 0;
  double u_right = 0;  // mean u_x of the right side at the end
};

RunCount run_jumpy(int stagnation) {
  auto mat = std::make_shared<JumpyElastic>(1e7, 0.05);
  Block b(mat);
  NewtonOptions o;
  o.dt = 0.1;
  o.dt_max = 0.1;
  o.dt_min = 1e-6;
  o.max_iterations = 40;
  o.tol_residual = 1e-3;
  o.tol_displacement = 1;
  o.stagnation_iterations = stagnation;
  NewtonSolver s(*b.model, b.loads, o);
  number_points(s);
  RunCount rc;
  s.log = [&](const std::string& l) {
    if (l.find("residual stagnates") != std::string::npos) ++rc.stagnation_cuts;
  };
  s.run();
  const auto& right = b.model->mesh().node_sets.at("right");
  for (int n : right) rc.u_right += s.displacement()[2 * n] / static_cast<double>(right.size());
  rc.updates = mat->updates;
  return rc;
}
}  // namespace

TEST(NewtonStagnation, WanderingStepsAreCutEarlyAndStillReachTheSolution) {
  const RunCount off = run_jumpy(0), on = run_jumpy(5);
  std::printf(
      "jumpy block: %ld material updates without the stagnation cut, %ld with it (%d stagnation "
      "cuts)\n",
      off.updates, on.updates, on.stagnation_cuts);
  EXPECT_GT(on.stagnation_cuts, 0);
  EXPECT_LT(on.updates, off.updates / 2);
  // Both end at the homogeneous solution u_x = nu / (1 - nu) 1e-3 at the right side, within
  // the jumps allowed by the residual tolerance (a few 1e-3 relative).
  for (const RunCount& r : {off, on}) EXPECT_NEAR(r.u_right / (0.3 / 0.7 * 1e-3), 1.0, 5e-3);
}

TEST(NewtonStagnation, ConvergingStepsAreUnchanged) {
  // Mohr-Coulomb block compressed past yield: Newton's residual falls at every iteration,
  // so even a stagnation cut of 2 iterations changes no bit.
  MohrCoulombParams p;
  p.E = 1e7;
  p.nu = 0.3;
  p.rho = 2000;
  p.cohesion = 1e3;
  p.friction_deg = 30;
  p.dilatancy_deg = 10;
  auto mc = std::make_shared<MohrCoulomb>(p);
  Block a(mc), b(mc);
  NewtonOptions o;
  o.dt = 0.1;
  o.tol_residual = 1e-10;
  o.tol_displacement = 1e-10;
  o.max_iterations = 30;
  NewtonSolver sa(*a.model, a.loads, o);
  o.stagnation_iterations = 2;
  o.accept_residual = 0.05;  // never used: every step converges
  NewtonSolver sb(*b.model, b.loads, o);
  int iterations = 0;
  while (!sa.finished()) {
    iterations += sa.step().iterations;
    sb.step();
    ASSERT_EQ(sa.time(), sb.time());
    for (std::size_t d = 0; d < sa.displacement().size(); ++d)
      ASSERT_EQ(sa.displacement()[d], sb.displacement()[d]);
  }
  EXPECT_GT(iterations, 10 + 10);  // plastic steps took several iterations each
  EXPECT_GT(sa.states()[0].eq_plastic_strain, 0);
}

namespace {
NewtonOptions floor_options(double accept) {
  NewtonOptions o;
  // Steps of 1e-4 strain that cannot be cut (dt_min = dt): the jumps, about 0.05 of the
  // stress increment, keep every step above tol_residual.
  o.dt = 0.1;
  o.dt_max = 0.1;
  o.dt_min = 0.1;
  o.max_iterations = 20;
  o.tol_residual = 1e-3;
  o.tol_displacement = 1;
  o.stagnation_iterations = 4;
  o.accept_residual = accept;
  return o;
}
}  // namespace

TEST(NewtonNoiseFloor, StalledStepsAreAcceptedAndTheirResidualIsNotAccumulated) {
  const double exact = 0.3 / 0.7 * 1e-3;  // u_x of the right side, homogeneous solution
  {
    auto mat = std::make_shared<JumpyElastic>(1e7, 0.05);
    Block b(mat);
    NewtonSolver s(*b.model, b.loads, floor_options(0));
    number_points(s);
    EXPECT_THROW(s.run(), RunError);  // without the floor the jumps stop the run
  }
  auto mat = std::make_shared<JumpyElastic>(1e7, 0.05);
  Block b(mat);
  const double accept = 0.05;
  NewtonSolver s(*b.model, b.loads, floor_options(accept));
  number_points(s);
  int stalled = 0, steps = 0;
  double worst = 0;
  s.run([&](const NewtonStepReport& r) {
    ++steps;
    stalled += r.stalled ? 1 : 0;
    worst = std::max(worst, r.residual);
    EXPECT_EQ(r.cuts, 0);
  });
  const auto& right = b.model->mesh().node_sets.at("right");
  double u = 0;
  for (int n : right) u += s.displacement()[2 * n] / static_cast<double>(right.size());
  std::printf("noise floor: %d of %d steps accepted stalled, worst residual %.3g, u_x error %.3g\n",
              stalled, steps, worst, u / exact - 1);
  EXPECT_GT(stalled, 0);
  EXPECT_LE(worst, accept);
  // The accepted residuals are not summed over the 10 steps (about 8e-2 here): the end
  // state is within one step's floor of the solution.
  EXPECT_LT(std::abs(u / exact - 1), worst);
}
