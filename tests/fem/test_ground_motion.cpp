// Seismic input through absorbing edges (docs/theory.md eq. 3.35): a one-dimensional
// plane-strain column (every node held vertically, so only vertical SV waves) on a
// compliant base, its dashpots driven by an outcrop velocity v_g(t). Closed forms:
//   homogeneous column: the free surface moves with the outcrop motion delayed by H / c_s,
//   v_top(t) = v_g(t - H / c_s), since the wave reflected at the surface leaves through
//   the base;
//   a soft layer (H, rho_1, c_1) over rock (rho_2, c_2): steady amplification of the
//   surface over the outcrop |F| = 1 / sqrt(cos^2 kH + a^2 sin^2 kH), k = omega / c_1,
//   a = rho_1 c_1 / (rho_2 c_2) (Kramer 1996, eq. 7.32), 1/a at the resonance kH = pi/2.
// Tolerances: 2 % of the peak (pulse), 2 % of the amplification (harmonic).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fem/explicit_solver.hpp"
#include "fem/linear_elastic.hpp"
#include "fem/mesh_generators.hpp"

using namespace fdem;
using namespace fdem::fem;

namespace {
constexpr double kNu = 0.25, kRho = 2000, kH = 10;  // layer thickness; rock below, also kH
const double kPiG = std::acos(-1.0);

struct Column {
  std::unique_ptr<FeModel> model;
  int top = 0;
};

// Shear wave speeds c_soft (y > kH) and c_rock (y < kH); 80 Q4 over 20 m.
Column make_column(double c_soft, double c_rock) {
  RectangleSpec rs;
  rs.lx = 0.5;
  rs.ly = 2 * kH;
  rs.nx = 1;
  rs.ny = 80;
  Mesh mesh = rectangle_mesh(rs);
  auto mat = [](double c) {
    const double G = kRho * c * c;
    return std::make_shared<LinearElastic>(2 * G * (1 + kNu), kNu, kRho);
  };
  std::vector<int> em(mesh.n_elements());
  for (int e = 0; e < mesh.n_elements(); ++e) {
    double yc = 0;
    const auto c = mesh.element(e);
    for (int n : c) yc += mesh.nodes[n].y() / static_cast<double>(c.size());
    em[e] = yc > kH ? 0 : 1;
  }
  Column col;
  col.top = mesh.node_sets.at("top_left")[0];
  col.model = std::make_unique<FeModel>(
      std::move(mesh), Integration::Default,
      std::vector<std::shared_ptr<const Material>>{mat(c_soft), mat(c_rock)}, em);
  return col;
}

Loads column_loads(const FeModel& model, const TimeFunction& vg) {
  std::vector<int> all(model.n_nodes());
  std::iota(all.begin(), all.end(), 0);
  Loads loads;
  loads.dirichlet.push_back({all, 1, false, TimeFunction::constant(0.0)});
  add_ground_motion(loads, model.mesh().edge_sets.at("bottom"), TimeFunction::integrated(vg, 0.0),
                    TimeFunction::constant(0.0));
  return loads;
}

// Outcrop acceleration table of v_g(t) = v0 sin(omega t) (sampled 64 times a period).
TimeFunction harmonic_acceleration(double v0, double omega, double t_end) {
  std::vector<double> t, a;
  const int n = static_cast<int>(std::ceil(t_end * omega / (2 * kPiG) * 64));
  for (int i = 0; i <= n; ++i) {
    t.push_back(t_end * i / n);
    a.push_back(v0 * omega * std::cos(omega * t.back()));
  }
  return TimeFunction::table(t, a);
}

// Steady amplification at kH = kh of a layer of contrast a = c_soft / c_rock.
double amplification(double c_soft, double c_rock, double kh) {
  Column col = make_column(c_soft, c_rock);
  const double omega = kh * c_soft / kH, period = 2 * kPiG / omega, t_end = 16 * period;
  const TimeFunction acc = harmonic_acceleration(0.1, omega, t_end);
  const Loads loads = column_loads(*col.model, acc);
  const TimeFunction vg = TimeFunction::integrated(acc, 0.0);
  ExplicitSolver s(*col.model, loads, {});
  double top_min = 1e300, top_max = -1e300, g_min = 1e300, g_max = -1e300;
  while (s.time() < t_end) {
    s.step();
    if (s.time() < t_end - 3 * period) continue;
    const double v = s.velocity()[2 * col.top], g = vg.value(s.time());
    top_min = std::min(top_min, v);
    top_max = std::max(top_max, v);
    g_min = std::min(g_min, g);
    g_max = std::max(g_max, g);
  }
  EXPECT_LT(std::abs(s.energies().balance()), 1e-3 * s.energies().external);
  return (top_max - top_min) / (g_max - g_min);
}
}  // namespace

TEST(GroundMotion, HomogeneousColumnSurfaceFollowsTheOutcropMotionDelayed) {
  const double c = 200;
  Column col = make_column(c, c);
  // Outcrop velocity: a smooth pulse v0 sin^2(pi t / T) for t < T (T = 0.25 s: 50 m waves).
  const double T = 0.25, v0 = 0.2;
  std::vector<double> t, a;
  for (int i = 0; i <= 200; ++i) {
    t.push_back(T * i / 200);
    a.push_back(v0 * kPiG / T * std::sin(2 * kPiG * t.back() / T));
  }
  const TimeFunction acc = TimeFunction::table(t, a);
  const TimeFunction vg = TimeFunction::integrated(acc, 0.0);
  ExplicitSolver s(*col.model, column_loads(*col.model, acc), {});
  double err = 0, peak = 0;
  while (s.time() < 2 * kH / c + 3 * T) {
    s.step();
    const double v = s.velocity()[2 * col.top], ref = vg.value(s.time() - 2 * kH / c);
    err = std::max(err, std::abs(v - ref));
    peak = std::max(peak, std::abs(v));
  }
  EXPECT_NEAR(peak, v0, 0.02 * v0);
  std::printf(
      "homogeneous column: peak %.4f m/s (outcrop %.2f), largest deviation from v_g(t - H/c) %.3g "
      "m/s\n",
      peak, v0, err);
  EXPECT_LT(err, 0.02 * v0) << "largest |v_top - v_g(t - H/c)| " << err;
  // Everything that came in left again through the base.
  const auto& e = s.energies();
  EXPECT_LT(e.kinetic + e.internal, 1e-3 * e.absorbed);
  EXPECT_LT(std::abs(e.balance()), 1e-3 * e.absorbed);
}

TEST(GroundMotion, SoftLayerOnRockAmplifiesAsTheClosedForm) {
  const double c1 = 100, c2 = 200, a = c1 / c2;  // same density
  for (double kh : {kPiG / 4, kPiG / 2, kPiG}) {
    const double ref = 1 / std::sqrt(std::pow(std::cos(kh), 2) + a * a * std::pow(std::sin(kh), 2));
    const double got = amplification(c1, c2, kh);
    std::printf("kH = %.4f: amplification %.4f, closed form %.4f (%.2f %%)\n", kh, got, ref,
                100 * (got / ref - 1));
    EXPECT_NEAR(got, ref, 0.02 * ref) << "kH = " << kh;
  }
}
