// Variants of the reduced landslide (cases/landslide, long: about a minute each):
//   seismic (case_seismic.json): the mass, standing at a basal friction of 32 degrees (it
//     creeps a few centimetres and stops without the record), fails when the 0.4 g record
//     enters through the absorbing base; energy balanced within 1 % of the work supplied;
//   rigid bedrock (case_rigid.json, every FE node held): the runout of the centre of mass
//     and its peak speed agree within 5 % between the coupled case and the same mass on
//     rigid walls of the same profile (README.md).
#include "tests/cases/landslide_checks.hpp"

namespace fdem::coupling::test {
namespace {

struct Outcome {
  double com_dx, front, front0, peak_speed, worst_balance;
};

Outcome outcome(const std::string& run_h5) {
  core::H5File f(run_h5, core::H5File::Mode::Read);
  EXPECT_EQ(f.read_string_attribute("/meta", "status"), "completed");
  EXPECT_LT(f.read_double_attribute("/meta", "settle_kinetic_ratio"), 1e-6);
  const auto stage = f.read_doubles("/series/stage"), front = f.read_doubles("/series/front");
  const auto vx = f.read_doubles("/series/com_vx"), vy = f.read_doubles("/series/com_vy");
  const auto err = f.read_doubles("/series/run_balance_error"),
             w = f.read_doubles("/series/run_work_in");
  std::size_t k0 = 0;
  while (k0 < stage.size() && stage[k0] == 0) ++k0;
  Outcome o{f.read_doubles("/series/com_dx").back(), front.back(), front.at(k0), 0, 0};
  for (std::size_t k = k0; k < err.size(); ++k) {
    o.peak_speed = std::max(o.peak_speed, std::hypot(vx[k], vy[k]));
    o.worst_balance = std::max(o.worst_balance, std::abs(err[k]) / std::max(w.back(), 1e-300));
  }
  return o;
}

// The seismic case without its record, to 18 s (10 s after the settle stage).
std::string unshaken() {
  omp_set_num_threads(1);
  core::Json j = core::load_json_file(kCases + "landslide/case_seismic.json");
  j["mesh"]["file"] = kCases + "landslide/" + j["mesh"]["file"].get<std::string>();
  j["trigger"].erase("seismic_set");
  j["trigger"].erase("acceleration_file");
  j["time"]["t_end"] = 18.0;
  auto o = fdem::test::write_case(j.dump(1), scratch("landslide_unshaken.json"),
                                  scratch("landslide_unshaken"), 1);
  EXPECT_EQ(cases::run_surface_case(j, o), 0);
  return o.out_dir + "/run.h5";
}

TEST(LandslideLong, SeismicRecordBringsDownAMassThatStandsWithoutIt) {
  const Outcome still = outcome(unshaken());
  const Outcome shaken = outcome(run_landslide("case_seismic.json", 1));
  std::printf(
      "unshaken: centre of mass moved %.3g m, front %.4g -> %.4g m; shaken: %.3g m, "
      "front %.4g -> %.4g m, peak speed %.3g m/s, largest |balance error| %.3g of the "
      "work supplied\n",
      still.com_dx, still.front0, still.front, shaken.com_dx, shaken.front0, shaken.front,
      shaken.peak_speed, shaken.worst_balance);
  EXPECT_LT(still.com_dx, 0.2);
  EXPECT_LT(std::abs(still.front - still.front0), 0.5);
  EXPECT_GT(shaken.com_dx, 5.0);
  EXPECT_GT(shaken.front, shaken.front0 + 5.0);
  EXPECT_LT(shaken.worst_balance, 1e-2);
}

TEST(LandslideLong, RigidBedrockRunoutAgreesWithTheCoupledRun) {
  const Outcome coupled = outcome(run_landslide("case_reduced.json", 1));
  const Outcome rigid = outcome(run_landslide("case_rigid.json", 1));
  const double d_com = rigid.com_dx / coupled.com_dx - 1,
               d_front = (rigid.front - rigid.front0) / (coupled.front - coupled.front0) - 1,
               d_speed = rigid.peak_speed / coupled.peak_speed - 1;
  std::printf(
      "coupled: centre of mass %.4g m, front advance %.4g m, peak speed %.4g m/s; "
      "rigid: %.4g m, %.4g m, %.4g m/s; differences %.2f %%, %.2f %%, %.2f %%\n",
      coupled.com_dx, coupled.front - coupled.front0, coupled.peak_speed, rigid.com_dx,
      rigid.front - rigid.front0, rigid.peak_speed, 100 * d_com, 100 * d_front, 100 * d_speed);
  // The 5 % on the runout of the centre of mass and its peak speed. The front
  // (the farthest disk of the main cluster) jumps as toe disks leave and join the cluster;
  // its advance differs by 13.5 % (README.md) and is printed, not checked.
  EXPECT_LT(std::abs(d_com), 0.05);
  EXPECT_LT(std::abs(d_speed), 0.05);
}

}  // namespace
}  // namespace fdem::coupling::test
