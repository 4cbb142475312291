#pragma once
// Checks shared by the reduced and the full landslide case (cases/landslide): the mass
// moves downslope, comes to rest (the stop criterion is met before t_end), and the energy
// ledger since the end of the settle stage balances within 1 % of the energy released.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/h5_file.hpp"
#include "tests/cases/surface_case_runner.hpp"

namespace fdem::coupling::test {

// Runs cases/landslide/<file> (its mesh and record paths made absolute) on `threads` threads;
// returns run.h5 of the output.
inline std::string run_landslide(const std::string& file, int threads) {
  omp_set_num_threads(threads);
  core::Json j = core::load_json_file(kCases + "landslide/" + file);
  j["mesh"]["file"] = kCases + "landslide/" + j["mesh"]["file"].get<std::string>();
  if (j.contains("trigger") && j["trigger"].contains("acceleration_file"))
    j["trigger"]["acceleration_file"] =
        kCases + "landslide/" + j["trigger"]["acceleration_file"].get<std::string>();
  auto o = fdem::test::write_case(j.dump(1), scratch("landslide_" + file), scratch("landslide"),
                                  threads);
  EXPECT_EQ(cases::run_surface_case(j, o), 0);
  return o.out_dir + "/run.h5";
}

inline void check_landslide(const std::string& run_h5, const char* name) {
  core::H5File f(run_h5, core::H5File::Mode::Read);
  EXPECT_EQ(f.read_string_attribute("/meta", "status"), "completed");
  // Start: the settled state is at rest (kinetic energy below 1e-6 of the potential).
  EXPECT_LT(f.read_double_attribute("/meta", "settle_kinetic_ratio"), 1e-6);
  // Comes to rest: the stop criterion ended the run.
  ASSERT_TRUE(f.has_attribute("/meta", "stop_reason")) << "the mass did not come to rest";
  const auto ke = f.read_doubles("/series/kinetic");
  const double peak = f.read_double_attribute("/meta", "kinetic_peak");
  EXPECT_LT(ke.back(), 1e-4 * peak);
  // Moves downslope: the centre of mass along +x and down, the front beyond its start.
  const auto dx = f.read_doubles("/series/com_dx"), dy = f.read_doubles("/series/com_dy");
  const auto front = f.read_doubles("/series/front"), stage = f.read_doubles("/series/stage");
  std::size_t k0 = 0;
  while (k0 < stage.size() && stage[k0] == 0) ++k0;
  ASSERT_LT(k0, stage.size());
  EXPECT_GT(dx.back(), 5.0);
  EXPECT_LT(dy.back(), -1.0);
  EXPECT_GT(front.back(), front[k0] + 5.0);
  // Travel angle of the centre of mass (Heim's ratio): a rigid block sliding on any
  // profile from rest to rest with basal friction mu dissipates mu m g Dx (for the small
  // slopes of its path mu m g cos(theta) ds = mu m g dx) and releases m g Dh, so
  // Dh / Dx = mu; the mass's internal dissipation and the higher friction of the first
  // seconds (the drop from 26 to 18 degrees) raise it.
  const double heim = -dy.back() / dx.back(), mu = std::tan(18.0 * 3.14159265358979 / 180);
  EXPECT_GT(heim, 0.95 * mu);
  EXPECT_LT(heim, 1.25 * mu);
  // Energy: |balance error since the settle stage| < 1 % of the work supplied since (the
  // potential energy released).
  const auto err = f.read_doubles("/series/run_balance_error"),
             w = f.read_doubles("/series/run_work_in");
  double worst = 0;
  for (std::size_t k = k0; k < err.size(); ++k)
    worst = std::max(worst, std::abs(err[k]) / std::max(w.back(), 1e-300));
  std::printf(
      "%s: centre of mass moved %.3g m, %.3g m; front %.4g -> %.4g m; stop at t = %.4g s; "
      "energy released %.4g J/m, largest |balance error| %.3g of it; start kinetic ratio %.3g; "
      "travel angle Dh/Dx %.4f = %.4f tan 18 deg\n",
      name, dx.back(), dy.back(), front[k0], front.back(),
      f.read_double_attribute("/meta", "stop_time"), w.back(), worst,
      f.read_double_attribute("/meta", "settle_kinetic_ratio"), heim, heim / mu);
  EXPECT_LT(worst, 1e-2);
  // The deposit profile is written.
  EXPECT_FALSE(f.read_doubles("/final/deposit_top").empty());
}

}  // namespace fdem::coupling::test
