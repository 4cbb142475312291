// The shipped surface-coupled cases run through `fdem run`'s runner (run_surface_case), and
// the case reader rejects bad input naming the file, the JSON path and the allowed range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "tests/coupling/surface_case_runner.hpp"

namespace fdem::coupling::test {
namespace {

// Largest |balance error| over the run, relative to the energy in play so far (the
// largest of the stored, dissipated and supplied energy).
double max_relative_balance_error(core::H5File& f) {
  const auto err = f.read_doubles("/series/balance_error"), st = f.read_doubles("/series/stored"),
             di = f.read_doubles("/series/dissipated"), w = f.read_doubles("/series/work_in");
  double scale = 0, worst = 0;
  for (std::size_t k = 0; k < err.size(); ++k) {
    scale = std::max({scale, st[k], di[k], std::abs(w[k])});
    if (scale > 0) worst = std::max(worst, std::abs(err[k]) / scale);
  }
  return worst;
}

// 300 disks dropped on a slab with a fixed bottom. After 1 s they are at rest on it: the
// bottom reaction (summed internal force of the bottom nodes) carries the disks and the
// slab, less the bottom row's own lumped weight, which the supports take directly.
TEST(SurfaceCases, ImpactCaseBalancesEnergyAndCarriesTheWeightOfTheDisks) {
  core::H5File f(run_edited("surface_impact", [](core::Json&) {}), core::H5File::Mode::Read);
  EXPECT_EQ(f.read_string_attribute("/meta", "status"), "completed");
  const double err = max_relative_balance_error(f);
  std::printf("surface_impact: max |balance error| = %.3g of the energy in play\n", err);
  EXPECT_LT(err, 1e-2);
  const auto n = f.read_doubles("/series/time").size();
  const int last = static_cast<int>(f.list("/particles").size()) - 1;
  const auto r = f.read_doubles("/particles/" + std::to_string(last) + "/radius");
  const auto x = f.read_doubles("/particles/" + std::to_string(last) + "/position");
  double disks = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    disks += 2500 * kPi * r[i] * r[i] * 9.81;
    EXPECT_GT(x[2 * i + 1], 0.0) << "disk " << i << " left the slab";
  }
  const double lx = 3.0, ly = 0.2, rho = 2000, ny = 10;
  const double slab = rho * lx * ly * 9.81, bottom_row = slab / ny / 2;
  const double reaction = f.read_doubles("/series/support_fy")[n - 1];
  std::printf("surface_impact: reaction %.6g N/m, weight carried %.6g N/m, DEM kinetic %.3g J/m\n", reaction,
              disks + slab - bottom_row, f.read_doubles("/series/dem_kinetic")[n - 1]);
  EXPECT_NEAR(reaction, disks + slab - bottom_row, 2e-3 * (disks + slab));
  // One XDMF index: the mesh, the disks and their contacts in each time step.
  std::ifstream xmf(f.path().substr(0, f.path().size() - 3) + ".xmf");
  std::stringstream b;
  b << xmf.rdbuf();
  const std::string t = b.str();
  EXPECT_HAS(t, "Name=\"mesh\"");
  EXPECT_HAS(t, "Name=\"particles\"");
  EXPECT_HAS(t, "/particles/" + std::to_string(last) + "/position");
  EXPECT_HAS(t, "/fields/" + std::to_string(last) + "/position");
}

core::Json& short_run(core::Json& j) {
  j["time"]["t_end"] = 1e-3;
  return j;
}

TEST(SurfaceCaseInput, RejectsUnknownInterfaceSet) {
  const auto m = error_of("surface_impact", [](core::Json& j) { short_run(j)["coupling"]["interface"] = "roof"; });
  EXPECT_HAS(m, "surface_impact.json: $.coupling.interface");
  EXPECT_HAS(m, "unknown edge set \"roof\"");
  EXPECT_HAS(m, "known edge sets: ");
  EXPECT_HAS(m, "top");
}

TEST(SurfaceCaseInput, RejectsDisksInsideTheFeRegionAtStart) {
  const auto m = error_of("surface_impact", [](core::Json& j) {
    short_run(j)["particles"]["lattice"]["origin"] = core::Json::array({1.3, -0.15});
  });
  EXPECT_HAS(m, "surface_impact.json: $.particles");
  EXPECT_HAS(m, "inside FE element");
  EXPECT_HAS(m, "the FE and DEM regions overlap");
}

TEST(SurfaceCaseInput, RejectsDisksPenetratingAnInterfaceEdgeAtStart) {
  // Disk centre above the slab top by 0.3 r: the overlap 0.7 r is more than half a radius.
  const auto m = error_of("surface_impact", [](core::Json& j) {
    short_run(j)["particles"] = core::Json::parse(R"({"source": "list", "list": [[1.5, 0.003, 0.01]]})");
  });
  EXPECT_HAS(m, "surface_impact.json: $.particles");
  EXPECT_HAS(m, "penetrates interface edge");
  EXPECT_HAS(m, "more than half its radius");
}

TEST(SurfaceCaseInput, RejectsTimeStepAboveTheFeLimit) {
  const auto m = error_of("surface_impact", [](core::Json& j) { short_run(j)["explicit"]["dt"] = 2e-4; });
  EXPECT_HAS(m, "surface_impact.json: $.explicit.dt: 0.0002 s is above the FE stable limit");
  EXPECT_HAS(m, "stiffened by the disk-edge springs");
  EXPECT_HAS(m, "allowed range (0, ");
}

TEST(SurfaceCaseInput, RejectsDemStepAboveTheDemLimitAndSubstepsCure) {
  // Stiff disk-disk springs: the DEM limit 0.3 sqrt(m_min / k) falls below the FE step.
  auto stiff = [](core::Json& j) {
    short_run(j)["contact"]["kn"] = 1e9;
    j["explicit"]["dt"] = 5e-5;
  };
  const auto m = error_of("surface_impact", stiff);
  EXPECT_HAS(m, "surface_impact.json: $.explicit.dt: the DEM step dt / coupling.substeps = 5e-05 / 1");
  EXPECT_HAS(m, "above the DEM stable limit");
  EXPECT_HAS(m, "raise $.coupling.substeps");
  EXPECT_EQ(error_of("surface_impact", [&](core::Json& j) {
              stiff(j);
              j["coupling"]["substeps"] = 10;
            }),
            "");
}

TEST(SurfaceCaseInput, RejectsUnknownKeysBadRangesAndBondsWithoutStrength) {
  EXPECT_HAS(error_of("surface_impact", [](core::Json& j) { short_run(j)["coupling"]["substep"] = 2; }),
             "$.coupling.substep");
  const auto r = error_of("surface_impact", [](core::Json& j) { short_run(j)["coupling"]["substeps"] = 0; });
  EXPECT_HAS(r, "$.coupling.substeps");
  EXPECT_HAS(r, "[1, 10000]");
  EXPECT_HAS(error_of("surface_impact", [](core::Json& j) { short_run(j)["coupling"]["contact"]["kn"] = -1; }),
             "$.coupling.contact.kn");
  EXPECT_HAS(error_of("surface_impact", [](core::Json& j) { short_run(j)["coupling"]["bond"] = true; }),
             "$.coupling.bond: bonds need coupling.contact.bond_normal_strength");
  EXPECT_HAS(error_of("surface_impact", [](core::Json& j) { short_run(j)["time"].erase("t_end"); }),
             "$.time.t_end");
}

}  // namespace
}  // namespace fdem::coupling::test
