// The shipped FE cases run as tests (docs/theory.md §9: every example is also a test), and the
// case-file reader rejects bad input with the file, the JSON path and the allowed range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "core/h5_file.hpp"
#include "tests/support/case_run.hpp"

using namespace fdem;
using fdem::core::Json;
using fdem::test::scratch;

namespace {
const std::string kCases = std::string(FDEM_SOURCE_DIR) + "/cases/";

std::string text_of(const std::string& p) {
  std::ifstream in(p);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

cases::RunOptions options(const std::string& case_path, const std::string& out) {
  cases::RunOptions o;
  o.case_path = case_path;
  o.case_text = text_of(case_path);
  o.out_dir = scratch(out);
  o.progress = false;
  return o;
}

std::string run_case(const std::string& name) {
  const std::string p = kCases + name + "/case.json";
  const auto o = options(p, name);
  EXPECT_EQ(cases::run_fem_case(core::load_json_file(p), o), 0);
  return o.out_dir + "/run.h5";
}

// The options of a run of j written to the scratch file <name>.json.
cases::RunOptions write_scratch_case(const Json& j, const std::string& name) {
  return test::write_case(j.dump(1), scratch(name + ".json"), scratch(name));
}

// Runs a modified copy of a case; returns the InputError message ("" if none).
std::string error_of(const std::string& base, const std::function<void(Json&)>& edit) {
  Json j = test::shipped_case(base);
  edit(j);
  return test::error_of(cases::run_fem_case, j, write_scratch_case(j, "bad_" + base));
}
}  // namespace

TEST(FeCases, LameCaseMatchesClosedForm) {
  core::H5File f(run_case("fe_lame"), core::H5File::Mode::Read);
  // Inner-wall radial displacement (mean of the inner nodes' |u|) against Lamé.
  const double a = 0.007, b = 0.043, p = 1e5, E = 1e8, nu = 0.3;
  const double A = p * a * a / (b * b - a * a), B = p * a * a * b * b / (b * b - a * a);
  const double ur = (1 + nu) / E * ((1 - 2 * nu) * A * a + B / a);
  const auto ux = f.read_doubles("/series/inner_ux"), uy = f.read_doubles("/series/inner_uy");
  EXPECT_EQ(f.read_string_attribute("/meta", "status"), "completed");
  EXPECT_TRUE(f.exists("/fields/1/displacement"));
  EXPECT_TRUE(f.exists("/mesh/gauss_points"));
  // Mean of u over the bore nodes = u_r times the mean of (cos, sin) over them; compare |u|.
  const auto nodes = f.read_ints("/mesh/node_sets/inner");
  const auto x = f.read_doubles("/mesh/nodes"), u = f.read_doubles("/fields/1/displacement");
  for (auto n : nodes) EXPECT_NEAR(std::hypot(u[2 * n], u[2 * n + 1]) / ur, 1.0, 0.005);
  (void)ux;
  (void)uy;
  (void)x;
}

TEST(FeCases, CantileverCaseTipNearTimoshenko) {
  core::H5File f(run_case("fe_cantilever"), core::H5File::Mode::Read);
  const double P = 1e5, L = 8, D = 1, E = 2.1e11, nu = 0.3, I = D * D * D / 12;
  const double tip = -P * L * L * L / (3 * E * I) - P * (4 + 5 * nu) * D * D * L / (24 * E * I);
  const double uy = f.read_doubles("/series/tip_uy").back();
  // Clamped end instead of the closed form's end conditions: within 1% (stiffer).
  EXPECT_NEAR(uy / tip, 1.0, 0.01);
  EXPECT_LT(uy / tip, 1.0);
}

TEST(FeCases, WaveCaseArrivalAndEnergyBalance) {
  core::H5File f(run_case("fe_wave"), core::H5File::Mode::Read);
  const auto t = f.read_doubles("/series/time");
  const auto v4 = f.read_doubles("/series/x4_vx"), v8 = f.read_doubles("/series/x8_vx");
  auto arrival = [&](const std::vector<double>& v) {
    for (std::size_t k = 1; k < v.size(); ++k)
      if (v[k] >= 0.05) return t[k - 1] + (0.05 - v[k - 1]) / (v[k] - v[k - 1]) * (t[k] - t[k - 1]);
    return static_cast<double>(NAN);
  };
  const double c = 4.0 / (arrival(v8) - arrival(v4));
  EXPECT_NEAR(c / std::sqrt(2e8 / 2000), 1.0, 0.01);
  const double bal = f.read_doubles("/series/energy_balance").back();
  const double ext = f.read_doubles("/series/external_work").back();
  EXPECT_LT(std::abs(bal), 1e-3 * ext);
}

TEST(FeCases, FootingCaseReachesPrandtlWithinFivePercent) {
  core::H5File f(run_case("fe_footing"), core::H5File::Mode::Read);
  const double q = -f.read_doubles("/series/footing_fy").back() / 1.0;
  EXPECT_NEAR(q / ((2 + M_PI) * 1e4), 1.0, 0.05);
  EXPECT_GT(f.read_doubles("/series/iterations").size(), 5u);
}

TEST(FeCaseErrors, UnknownKeyIsRejectedWithItsPath) {
  const auto m = error_of("fe_lame", [](Json& j) { j["mesh"]["n_radail"] = 3; });
  EXPECT_HAS(m, "bad_fe_lame.json: $.mesh.n_radail: unknown key");
}
TEST(FeCaseErrors, OutOfRangeValueNamesTheRange) {
  const auto m = error_of("fe_lame", [](Json& j) { j["materials"][0]["nu"] = 0.7; });
  EXPECT_HAS(m, "$.materials[0].nu: value 0.7 is outside the allowed range [-0.999, 0.5)");
}
TEST(FeCaseErrors, UnknownSetNamesTheKnownSets) {
  const auto m = error_of("fe_lame", [](Json& j) { j["boundary"][2]["set"] = "bore"; });
  EXPECT_HAS(m, "$.boundary[2].set: unknown edge set \"bore\"");
  EXPECT_HAS(m, "known edge sets: bottom, inner, left, outer");
}
TEST(FeCaseErrors, UnknownElementSetForMaterial) {
  const auto m = error_of("fe_lame", [](Json& j) { j["materials"][0]["elements"] = "steel"; });
  EXPECT_HAS(m, "$.materials[0].elements: unknown element set \"steel\"");
}
TEST(FeCaseErrors, ExplicitStepAboveStableLimitIsRefused) {
  const auto m = error_of("fe_wave", [](Json& j) { j["explicit"]["dt"] = 1e-3; });
  EXPECT_HAS(m, "explicit time step dt=0.001 s exceeds the stable limit");
}
TEST(FeCaseErrors, DilatancyAboveFrictionIsRejected) {
  const auto m = error_of("fe_footing", [](Json& j) { j["materials"][0]["dilatancy_deg"] = 10; });
  EXPECT_HAS(m, "$.materials[0].dilatancy_deg: must not exceed friction_deg");
}
TEST(FeCaseErrors, MohrCoulombInPlaneStressIsRejected) {
  const auto m = error_of("fe_footing", [](Json& j) { j["analysis"]["plane"] = "stress"; });
  EXPECT_HAS(m, "$.materials[0].model: mohr_coulomb is plane strain only");
}
TEST(FeCaseErrors, TableTimesMustIncrease) {
  const auto m = error_of("fe_footing", [](Json& j) {
    auto& b = j["boundary"][4];
    b.erase("value");
    b.erase("t_ramp");
    b["function"] = "table";
    b["table_t"] = {0, 1, 0.5};
    b["table_v"] = {0, -0.01, -0.02};
  });
  EXPECT_HAS(m, "$.boundary[4].table_t: times must be strictly increasing");
}
TEST(FeCaseErrors, UnknownChoiceListsTheAllowedValues) {
  const auto m = error_of("fe_lame", [](Json& j) { j["mesh"]["element"] = "Q9"; });
  EXPECT_HAS(m, "$.mesh.element: unknown value \"Q9\", allowed: T3 | T6 | Q4 | Q8");
}
TEST(FeCaseErrors, MissingMeshFileIsNamed) {
  const auto m = error_of("fe_lame", [](Json& j) {
    j["mesh"] = Json{{"generator", "gmsh"}, {"file", "nothere.msh"}};
  });
  EXPECT_HAS(m, "nothere.msh: cannot open the mesh file");
}
TEST(FeCaseErrors, GmshCaseWithUnknownPhysicalGroup) {
  const auto m = error_of("fe_lame", [](Json& j) {
    j["mesh"] = Json{{"generator", "gmsh"},
                     {"file", std::string(FDEM_SOURCE_DIR) + "/tests/fem/data/square_q8.msh"}};
    j["boundary"][0]["set"] = "floor";
  });
  EXPECT_HAS(m, "$.boundary[0].set: unknown node set \"floor\" in mesh");
  EXPECT_HAS(m, "square_q8.msh");
}
TEST(FeCaseErrors, AnnulusOuterRadiusInsideInnerIsRejected) {
  const auto m = error_of("fe_lame", [](Json& j) { j["mesh"]["r_outer"] = 0.005; });
  EXPECT_HAS(m, "$.mesh.r_outer: must be larger than r_inner");
}
TEST(FeCases, DescribeListsEveryFeSection) {
  const std::string d = cases::describe_fem_case();
  for (const char* k : {"$.mesh.generator", "$.materials[].friction_deg", "$.boundary[].type",
                        "$.explicit.rayleigh_beta", "$.static.dt_min", "$.output.probes[].set"})
    EXPECT_HAS(d, k);
}

TEST(FeCaseErrors, FailingRunThrowsRunErrorAndKeepsOutputValid) {
  // The footing case under load control beyond the Prandtl load: Newton fails, the run
  // stops with RunError after writing the last converged fields and status "failed".
  const std::string p = kCases + "fe_footing/case.json";
  Json j = core::load_json_file(p);
  j["mesh"]["nx"] = 6;
  j["mesh"]["ny"] = 5;
  j["mesh"]["sets"][0]["box"] = {0, 0, 1, 0};
  auto& b = j["boundary"][4];
  b = Json{{"type", "pressure"},
           {"set", "footing"},
           {"function", "ramp"},
           {"value", 8e4},
           {"t_ramp", 1}};
  j["static"]["dt_min"] = 1e-3;
  j["static"]["max_iterations"] = 12;
  const auto o = write_scratch_case(j, "failing_footing");
  EXPECT_HAS(test::error_of<RunError>(cases::run_fem_case, j, o), "below dt_min");
  core::H5File f(o.out_dir + "/run.h5", core::H5File::Mode::Read);
  EXPECT_EQ(f.read_string_attribute("/meta", "status"), "failed");
  EXPECT_GT(f.read_doubles("/series/time").back(), 0.5);
  EXPECT_TRUE(f.exists("/fields/1/displacement"));
}

TEST(FeCases, PressureFootingUnderDisplacementControlReachesPrandtl) {
  // The footing case loaded by a pressure ramp (8 c at t = 1, above the limit) instead of a
  // settlement, under control of the footing's mean settlement: the load level found
  // reaches the Prandtl pressure, which load control cannot pass.
  const std::string p = kCases + "fe_footing/case.json";
  Json j = core::load_json_file(p);
  j["boundary"][4] = Json{{"type", "pressure"},
                          {"set", "footing"},
                          {"function", "ramp"},
                          {"value", 8e4},
                          {"t_ramp", 1}};
  j["static"]["control"] =
      Json{{"set", "footing"}, {"component", "y"}, {"increment", -2.5e-3}, {"end", -0.05}};
  const auto o = write_scratch_case(j, "pressure_footing");
  ASSERT_EQ(cases::run_fem_case(j, o), 0);
  core::H5File f(o.out_dir + "/run.h5", core::H5File::Mode::Read);
  const auto t = f.read_doubles("/series/time");
  const double q = 8e4 * t.back() / 1e4;
  std::printf("pressure footing under settlement control: q/c = %.4f at 5 cm (Prandtl %.4f)\n", q,
              2 + M_PI);
  EXPECT_NEAR(q / (2 + M_PI), 1.0, 0.05);
}
TEST(FeCaseErrors, ControlWithAMovingPrescribedDisplacementIsRefused) {
  const auto m = error_of("fe_footing", [](Json& j) {
    j["static"]["control"] =
        Json{{"set", "footing"}, {"component", "y"}, {"increment", -1e-3}, {"end", -0.05}};
  });
  EXPECT_HAS(m, "changes after control_from");
}
TEST(FeCaseErrors, ControlEndBehindTheIncrementIsRefused) {
  const auto m = error_of("fe_footing", [](Json& j) {
    j["static"]["control"] = Json{{"set", "footing"}, {"increment", -1e-3}, {"end", 0.05}};
  });
  EXPECT_HAS(m, "$.static.control.end: must lie beyond 0");
}

namespace {
// The cantilever case under its own weight instead of the end load, in load steps of 0.25
// (issue: a static analysis under constant gravity failed after its first step).
std::string run_gravity_block(bool follows) {
  const std::string p = kCases + "fe_cantilever/case.json";
  Json j = core::load_json_file(p);
  j["boundary"].erase(2);  // the end load
  j["analysis"]["gravity"] = Json::array({0.0, -9.81});
  if (follows) j["analysis"]["gravity_follows_load"] = true;
  j["static"]["dt"] = 0.25;
  const auto o =
      write_scratch_case(j, std::string("gravity_") + (follows ? "follows" : "constant"));
  EXPECT_EQ(cases::run_fem_case(j, o), 0);
  return o.out_dir + "/run.h5";
}
}  // namespace

TEST(FeCases, ConstantGravityStaticRunConvergesAtOnceAfterTheFirstStep) {
  core::H5File f(run_gravity_block(false), core::H5File::Mode::Read);
  const auto t = f.read_doubles("/series/time");
  const auto it = f.read_doubles("/series/iterations");
  const auto uy = f.read_doubles("/series/tip_uy");
  ASSERT_EQ(t.size(), 5u);  // the initial state and four steps
  EXPECT_EQ(t.back(), 1.0);
  EXPECT_LT(uy[1], 0.0);
  for (std::size_t k = 2; k < t.size(); ++k) {
    EXPECT_EQ(it[k], 0) << "step " << k;  // the load did not change: accepted as it was
    EXPECT_EQ(uy[k], uy[1]) << "step " << k;
  }
}

TEST(FeCases, GravityFollowingTheLoadFactorGrowsWithIt) {
  core::H5File c(run_gravity_block(false), core::H5File::Mode::Read);
  core::H5File f(run_gravity_block(true), core::H5File::Mode::Read);
  const auto t = f.read_doubles("/series/time");
  const auto uy = f.read_doubles("/series/tip_uy");
  ASSERT_EQ(t.size(), 5u);
  // Linear elastic: the deflection grows as g t and ends where the constant gravity is.
  for (std::size_t k = 1; k < t.size(); ++k) {
    EXPECT_GT(f.read_doubles("/series/iterations")[k], 0) << "step " << k;
    EXPECT_NEAR(uy[k] / (t[k] * uy.back()), 1.0, 1e-9) << "t=" << t[k];
  }
  EXPECT_NEAR(uy.back() / c.read_doubles("/series/tip_uy").back(), 1.0, 1e-9);
}

TEST(FeCaseErrors, GravityFollowingTheLoadNeedsAStaticAnalysis) {
  const auto e = error_of("fe_wave", [](Json& j) { j["analysis"]["gravity_follows_load"] = true; });
  EXPECT_HAS(e, "gravity_follows_load");
  EXPECT_HAS(e, "only a static analysis");
}

TEST(FeCases, SecondGradientLameRunWritesRelaxedGradientAndDoubleStress) {
  // Lamé with a small internal length (l = sqrt(D/E) = 0.3 mm, r_int = 7 mm): close to the
  // classical solution, plus the second-gradient fields in the output.
  Json j = test::shipped_case("fe_lame");
  j["static"]["second_gradient"] = {{"modulus", 1e8 * 0.3e-3 * 0.3e-3}};
  const auto o = write_scratch_case(j, "fe_lame_sg");
  ASSERT_EQ(cases::run_fem_case(j, o), 0);
  core::H5File f(o.out_dir + "/run.h5", core::H5File::Mode::Read);
  EXPECT_EQ(f.read_string_attribute("/meta", "status"), "completed");
  const double a = 0.007, b = 0.043, p = 1e5, E = 1e8, nu = 0.3;
  const double A = p * a * a / (b * b - a * a), B = p * a * a * b * b / (b * b - a * a);
  const double ur = (1 + nu) / E * ((1 - 2 * nu) * A * a + B / a);
  const auto u = f.read_doubles("/fields/1/displacement");
  double worst = 0;
  for (auto n : f.read_ints("/mesh/node_sets/inner"))
    worst = std::max(worst, std::abs(std::hypot(u[2 * n], u[2 * n + 1]) / ur - 1));
  std::printf("Lame with l = 0.3 mm: max | |u| / u_r(Lame) - 1 | at the bore = %.2e\n", worst);
  EXPECT_LT(worst, 0.02);
  const std::size_t ne = 16 * 8, ngp = 4;
  EXPECT_EQ(f.read_doubles("/fields/1/relaxed_gradient").size(), ne * ngp * 4);
  EXPECT_EQ(f.read_doubles("/fields/1/double_stress").size(), ne * ngp * 8);
  EXPECT_EQ(f.read_doubles("/fields/1/multiplier").size(), ne * 4);
  EXPECT_EQ(f.read_doubles("/fields/1/cell/double_stress_norm").size(), ne);
  // psi = grad u, up to the interpolation: psi_xx, psi_yy and (psi_xy + psi_yx) / 2 against
  // the strain of the Q8 displacements at the Gauss points.
  const auto psi = f.read_doubles("/fields/1/relaxed_gradient");
  const auto eps = f.read_doubles("/fields/1/strain");
  double dmax = 0, emax = 0;
  for (std::size_t k = 0; k < ne * ngp; ++k) {
    const double d[3] = {psi[4 * k] - eps[4 * k], psi[4 * k + 3] - eps[4 * k + 1],
                         0.5 * (psi[4 * k + 1] + psi[4 * k + 2]) - eps[4 * k + 2]};
    for (int c = 0; c < 3; ++c) {
      dmax = std::max(dmax, std::abs(d[c]));
      emax = std::max(emax, std::abs(eps[4 * k + c]));
    }
  }
  std::printf("max |psi - eps| = %.2e of max |eps| = %.2e\n", dmax, emax);
  EXPECT_LT(dmax, 0.05 * emax);
}

TEST(FeCaseErrors, SecondGradientModulusMustBePositive) {
  const auto m = error_of("fe_lame", [](Json& j) {
    j["static"]["second_gradient"] = {{"modulus", 0}};
  });
  EXPECT_HAS(m, "$.static.second_gradient.modulus: value 0 is outside the allowed range (0, inf)");
}

TEST(FeCaseErrors, SecondGradientNeedsQ8) {
  const auto m = error_of("fe_lame", [](Json& j) {
    j["mesh"]["element"] = "Q4";
    j["static"]["second_gradient"] = {{"modulus", 1.0}};
  });
  EXPECT_HAS(m, "$.static.second_gradient: ");
  EXPECT_HAS(m, "needs Q8 elements");
}

TEST(FeCaseErrors, SecondGradientNeedsAStaticAnalysis) {
  const auto m = error_of("fe_wave", [](Json& j) {
    j["static"]["second_gradient"] = {{"modulus", 1.0}};
  });
  EXPECT_HAS(m, "offered for static analyses only");
}

TEST(FeCaseErrors, SofteningKeysAreChecked) {
  auto m = error_of("fe_footing", [](Json& j) { j["materials"][0]["residual_cohesion"] = 2e4; });
  EXPECT_HAS(m, "$.materials[0].residual_cohesion: must not exceed cohesion");
  m = error_of("fe_footing", [](Json& j) { j["materials"][0]["softening_modulus"] = 1e5; });
  EXPECT_HAS(m, "$.materials[0].softening_modulus: value 100000 is outside the allowed range");
  m = error_of("fe_footing", [](Json& j) { j["materials"][0]["softening_modulus"] = -1e9; });
  EXPECT_HAS(m, "$.materials[0].softening_modulus: mohr_coulomb: softening_modulus");
  EXPECT_HAS(m, "too steep");
}
