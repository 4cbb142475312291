// Entries of the wave-transmission table of cases/bridging_wave/README.md (made by
// scripts/bridging_wave_table.py, whose case files these are): a Gaussian-modulated P-wave
// packet runs from an FE strip (the lattice strip's continuum, bridging.match_strip) through
// the bridging zone into a 4-row bonded hexagonal lattice; R_E is the kinetic energy of the
// difference between the coupled FE field and an all-FE reference bar's, left of the zone,
// once the packet has gone there and back, over the initial kinetic energy. Element size
// h = 2 disk spacings, cubic weights over a zone 4h wide, and the abrupt interface.
// Targets of the issue: R_E <= 1e-3 at lambda >= 10 h, <= 1e-4 at lambda >= 20 h (met here by
// the nodal tie; the particle tie gives 1.5e-4 at 20 h: README), each variant below the
// abrupt interface. The values must also be the table's to 2 % (they are deterministic; the
// margin covers compilers).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <string>

#include "cases/run_options.hpp"
#include "core/h5_file.hpp"
#include "tests/support/case_run.hpp"

namespace {

using fdem::core::Json;

// The table's case for element size h = 2 d, wavelength lam_h h and `kind` (particle, nodal,
// abrupt): as scripts/bridging_wave_table.py writes it.
Json wave_case(int lam_h, const std::string& kind) {
  Json c = fdem::test::shipped_case("bridging_wave");
  const double r = 0.005, h = 0.02, H = 7 * r, zone0 = 1.0, width = 4 * h;
  const double E2d = 2e6 / std::sqrt(3.0) * 0.810989, rho = 2500 * M_PI / (2 * std::sqrt(3.0));
  const double speed = std::sqrt(E2d / rho);
  const double lam = lam_h * h, sigma = 0.6 * lam, centre = zone0 - 4 * sigma - h;
  const double travel = 2 * (zone0 + 0.5 * width - centre), t = travel / speed;
  double x0 = centre - 4 * sigma - 0.5 * travel - 2 * h;
  x0 = zone0 - h * std::ceil((zone0 - x0) / h);
  const double lattice = 0.5 * travel + 4 * sigma + 4 * h;
  const bool abrupt = kind == "abrupt";
  const double end = abrupt ? zone0 : zone0 + width;
  c["mesh"]["origin"] = Json::array({x0, 0.0});
  c["mesh"]["lx"] = end - x0;
  c["mesh"]["ly"] = H;
  c["mesh"]["nx"] = static_cast<int>(std::lround((end - x0) / h));
  c["mesh"]["ny"] = 2;
  c["particles"]["hexagonal"]["columns"] = static_cast<int>(lattice / (std::sqrt(3.0) * r));
  c["bridging"]["constraint"] = abrupt ? "particle" : kind;
  c["bridging"]["profile"] = "cubic";
  c["bridging"]["match_strip"] = true;
  Json zone = {{"shape", "box"}, {"fe_side", "left"}};
  if (abrupt) {
    c["particles"]["hexagonal"]["origin"] = Json::array({zone0 - r, -0.5 * r});
    c["bridging"]["abrupt"] = true;
    zone["lo"] = Json::array({zone0 - 0.1 * r, 0.0});
    zone["hi"] = Json::array({zone0 + 0.1 * r, H});
  } else {
    zone["lo"] = Json::array({zone0, 0.0});
    zone["hi"] = Json::array({zone0 + width, H});
  }
  c["bridging"]["zones"] = Json::array({zone});
  c["pulse"]["center"] = centre;
  c["pulse"]["sigma"] = sigma;
  c["pulse"]["wavelength"] = lam;
  c["pulse"]["measure_time"] = t;
  c["pulse"]["measure_from"] = x0 - 1;
  c["pulse"]["reference_length"] = lattice;
  c["time"]["t_end"] = t * 1.001;
  c["output"] = {{"every", 1000000}, {"series_every", 1000000}};
  return c;
}

double reflection(int lam_h, const std::string& kind) {
  omp_set_num_threads(1);
  const std::string name = "bridging_wave_l" + std::to_string(lam_h) + "_" + kind;
  const Json c = wave_case(lam_h, kind);
  const auto o = fdem::test::write_case(c.dump(1), fdem::test::scratch(name + ".json"),
                                        fdem::test::scratch(name), 1);
  EXPECT_EQ(fdem::cases::run_bridging_case(c, o), 0);
  fdem::core::H5File f(o.out_dir + "/run.h5", fdem::core::H5File::Mode::Read);
  return f.read_double_attribute("/meta", "reflection_ratio");
}

}  // namespace

TEST(BridgingWave, ReflectionOfTheZoneAgainstTheTargetsAndTheAbruptInterface) {
  struct Entry {
    int lam_h;
    const char* kind;
    double table, target;
  };
  const Entry entries[] = {
      {10, "particle", 4.672e-4, 1e-3}, {10, "nodal", 2.397e-4, 1e-3}, {10, "abrupt", 7.796e-3, 0},
      {20, "nodal", 4.448e-5, 1e-4},    {20, "abrupt", 1.936e-3, 0},
  };
  double abrupt10 = 0, abrupt20 = 0;
  for (const auto& e : entries) {
    const double r = reflection(e.lam_h, e.kind);
    std::printf("lambda/h = %d, %s: R_E = %.4g (table %.4g)\n", e.lam_h, e.kind, r, e.table);
    EXPECT_NEAR(r, e.table, 0.02 * e.table);
    if (e.target > 0) {
      EXPECT_LT(r, e.target);
    }
    if (std::string(e.kind) == "abrupt") (e.lam_h == 10 ? abrupt10 : abrupt20) = r;
  }
  // The zone reflects an order of magnitude less than the abrupt interface.
  EXPECT_GT(abrupt10, 10 * 4.672e-4);
  EXPECT_GT(abrupt20, 10 * 4.448e-5);
}
