// Reduced hollow cylinder (the case file with a coarse mesh, 144-disk RVEs and the first
// step of stage 1 only): the elastic start matches Lamé with the RVE's elastic moduli.
// The full mesh and RVEs: test_long_fe2_hollow_cylinder.cpp.
#include <gtest/gtest.h>

#include "core/params.hpp"
#include "fe2_hollow_cylinder_check.hpp"

TEST(Fe2HollowCylinder, ReducedElasticStartMatchesLame) {
  auto j = fdem::core::load_json_file(std::string(FDEM_SOURCE_DIR) + "/cases/fe2_hollow_cylinder/case.json");
  j["mesh"]["n_radial"] = 4;
  j["mesh"]["n_angular"] = 2;
  j["rve"]["generate"]["nx"] = 12;
  j["rve"]["generate"]["ny"] = 12;
  j["analysis"]["t_end"] = 0.02;
  j["static"]["dt"] = 0.01;
  j["output"] = {{"every", 1}};
  const auto r = fe2test::hollow_cylinder_elastic_start(j, std::string(FDEM_BINARY_DIR) + "/test_out/fe2_hc_reduced", 1);
  EXPECT_LT(r.ur_fe, 0.0);  // the inner wall moves in when its pressure drops
  EXPECT_LT(std::abs(r.ur_fe - r.ur_lame), 0.05 * std::abs(r.ur_lame));
}
