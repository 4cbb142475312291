// Checkpoint and restart (docs/user_guide.md, docs/reliability.md): a run restarted from a
// mid-run checkpoint writes, dataset by dataset and bit for bit, the output of the
// uninterrupted run, whether it continues into a new folder or into the folder of the run
// it continues; a checkpoint that does not fit the case is refused before any work.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "core/h5_file.hpp"
#include "tests/support/case_run.hpp"
#include "tests/support/same_output.hpp"

namespace fs = std::filesystem;
using fdem::cases::RunOptions;
using fdem::core::Json;
using fdem::test::CaseRunner;

namespace {

// Disks fall under gravity into a box, get bonded, then a servo wall pushes them with more
// friction and local damping: walls, servo, bonds, friction changes and the energy ledger
// all carry state across the checkpoint.
const char* kBox = R"({
  "name": "box",
  "particles": {"source": "lattice", "density": 2500,
                "lattice": {"nx": 12, "ny": 10, "radius_min": 1e-3, "radius_max": 1.3e-3,
                            "gap": 0.02, "jitter": 0.5, "seed": 4}},
  "contact": {"kn": 1e6, "kt": 5e5, "mu": 0.3, "damping": "restitution", "restitution": 0.5,
              "bond_normal_strength": 2.0, "bond_shear_strength": 2.0},
  "walls": [{"name": "floor", "a": [0, 0], "b": [0.04, 0]},
            {"name": "left", "a": [0, 0.06], "b": [0, 0]},
            {"name": "right", "a": [0.04, 0], "b": [0.04, 0.06]},
            {"name": "top", "a": [0.04, 0.045], "b": [0, 0.045]}],
  "gravity": [0, -400],
  "stages": [{"name": "fall", "steps": 700},
             {"name": "bond", "steps": 300, "bond": true, "friction": 0.5},
             {"name": "push", "steps": 600, "local_damping": 0.1,
              "walls": [{"name": "top", "target_force": 5.0, "gain": 1e-3, "max_speed": 0.05}]}],
  "output": {"interval": 50, "snapshot_interval": 250, "contacts": true}
})";

// A periodic cell compacted by the PI stress servo, then sheared: cell, servo integral and
// the neighbour list's drift since its last rebuild carry state.
const char* kCell = R"({
  "name": "cell",
  "particles": {"source": "lattice", "density": 2650,
                "lattice": {"nx": 10, "ny": 10, "radius_min": 0.5e-3, "radius_max": 1e-3,
                            "gap": 0.02, "jitter": 0.8, "seed": 3}},
  "boundary": {"kind": "periodic"},
  "contact": {"kn": 1e8, "kt": 5e7, "mu": 0.0, "damping": "restitution", "restitution": 0.5},
  "damping": {"local": 0.2},
  "stages": [{"name": "compaction", "steps": 900,
              "cell": {"stress_xx": -1e5, "stress_yy": -1e5, "servo_gain": 300.0,
                       "max_strain_rate": 300.0, "servo_integral_time": 1e-3},
              "until": {"unbalanced_force": 1e-9, "check_interval": 100}},
             {"name": "shear", "steps": 700, "friction": 0.5,
              "cell": {"velocity_gradient": [0, 20, 0, -20], "stress_xx": -1e5,
                       "servo_gain": 100.0, "servo_integral_time": 1e-4, "max_strain_rate": 50.0}}],
  "output": {"interval": 40, "snapshot_interval": 400, "contacts": true}
})";

std::string with_checkpoints(const char* text, long long every) {
  Json j = Json::parse(text);
  j["output"]["checkpoint_every"] = every;
  return j.dump();
}

RunOptions options(const std::string& text, const std::string& tag, int threads = 1) {
  const fs::path dir = fs::path(fdem::test::scratch(tag));
  fs::remove_all(dir);
  return fdem::test::write_case(text, (dir / "case.json").string(), (dir / "out").string(),
                                threads);
}

int run(CaseRunner runner, const RunOptions& o) {
  return runner(fdem::core::load_json_file(o.case_path), o);
}

// Runs the case through, with checkpoints every `every` steps (the last one is mid-run),
// restarts from the last one into a new folder and into the run's own folder; each output
// is the uninterrupted run's.
void expect_restart_bit_for_bit(CaseRunner runner, const char* text, long long every, int threads) {
  const RunOptions plain = options(text, "plain", threads);
  ASSERT_EQ(run(runner, plain), 0);
  const RunOptions first = options(with_checkpoints(text, every), "first", threads);
  ASSERT_EQ(run(runner, first), 0);
  const std::string checkpoint = first.out_dir + "/checkpoint.h5";
  ASSERT_TRUE(fs::exists(checkpoint));
  const auto a = plain.out_dir + "/run.h5";
  EXPECT_GT(fdem::test::expect_same_output(a, first.out_dir + "/run.h5"), 10u);

  RunOptions elsewhere = first;
  elsewhere.out_dir = first.out_dir + "_restarted";
  elsewhere.restart = checkpoint;
  ASSERT_EQ(run(runner, elsewhere), 0);
  EXPECT_GT(fdem::test::expect_same_output(a, elsewhere.out_dir + "/run.h5"), 10u);

  RunOptions in_place = first;
  in_place.restart = fs::path(checkpoint).parent_path().string() + "/kept.h5";
  fs::copy_file(checkpoint, in_place.restart);
  ASSERT_EQ(run(runner, in_place), 0);
  EXPECT_GT(fdem::test::expect_same_output(a, first.out_dir + "/run.h5"), 10u);
}

TEST(DemRestart, BoxWithWallsBondsAndServoContinuesBitForBit) {
  expect_restart_bit_for_bit(fdem::cases::run_dem_case, kBox, 900, 1);
}

TEST(DemRestart, PeriodicCellWithPiServoContinuesBitForBitOnTwoThreads) {
  expect_restart_bit_for_bit(fdem::cases::run_dem_case, kCell, 1100, 2);
}

TEST(DemRestart, CheckpointFromTheMiddleOfAStageWithUntilContinuesBitForBit) {
  expect_restart_bit_for_bit(fdem::cases::run_dem_case, kCell, 300, 1);
}

// The shipped pulse in a bar (explicit FE), made smaller; with `plastic`, of Mohr-Coulomb
// clay that yields behind the front (Gauss-point plastic strain), with Rayleigh damping.
std::string bar(bool plastic) {
  Json j = fdem::test::shipped_case("fe_wave");
  j["mesh"]["nx"] = 100;
  j["output"]["every"] = 20;
  if (plastic) {
    j["materials"][0] = Json::parse(R"({"name": "bar", "model": "mohr_coulomb", "E": 2e8,
        "nu": 0.2, "rho": 2000, "cohesion": 1e4, "friction_deg": 20, "dilatancy_deg": 0})");
    j["explicit"]["rayleigh_alpha"] = 5.0;
    j["explicit"]["rayleigh_beta"] = 1e-5;
  }
  return j.dump();
}

TEST(FemRestart, ElasticBarContinuesBitForBit) {
  expect_restart_bit_for_bit(fdem::cases::run_fem_case, bar(false).c_str(), 70, 1);
}

TEST(FemRestart, PlasticDampedBarContinuesBitForBitOnTwoThreads) {
  expect_restart_bit_for_bit(fdem::cases::run_fem_case, bar(true).c_str(), 70, 2);
}

// cases/column_collapse: the gate is removed at the start of the collapse stage; the
// checkpoint (step 40000 of about 71000) falls after it, so the restart takes the gate out
// again and its /series columns go on from where it was.
TEST(DemRestart, ColumnCollapseAfterTheGateIsRemovedContinuesBitForBit) {
  const Json j = fdem::test::shipped_case("column_collapse");
  expect_restart_bit_for_bit(fdem::cases::run_dem_case, j.dump().c_str(), 40000, 1);
}

// The pulse of cases/fe_wave/absorbing.json leaving through its absorbing end: the
// checkpoint (step 240 of about 430, t ~ 0.034 s) falls while the dashpots work, so their
// last forces and absorbed work must be restored.
TEST(FemRestart, PulseLeavingThroughAnAbsorbingEndContinuesBitForBit) {
  const Json j =
      fdem::core::load_json_file(std::string(FDEM_SOURCE_DIR) + "/cases/fe_wave/absorbing.json");
  expect_restart_bit_for_bit(fdem::cases::run_fem_case, j.dump().c_str(), 240, 1);
}

// The shipped strip footing (static Newton, Mohr-Coulomb soil), made smaller: the soil
// yields under the footing and the load steps grow (from 0.05 to 0.075): plastic strain and
// the next step size carry state across the checkpoint. `controlled`: a pressure ramp under control
// of the footing's mean settlement (cases/fe_footing: the Prandtl load), with the extrapolating
// predictor, so the next dq and the last accepted increment are restored too.
std::string footing(bool controlled) {
  Json j = fdem::test::shipped_case("fe_footing");
  j["mesh"]["nx"] = 12;
  j["mesh"]["ny"] = 10;
  j["output"]["every"] = 1;
  if (controlled) {
    j["boundary"][4] = Json{{"type", "pressure"},
                            {"set", "footing"},
                            {"function", "ramp"},
                            {"value", 8e4},
                            {"t_ramp", 1}};
    j["static"]["control"] =
        Json{{"set", "footing"}, {"component", "y"}, {"increment", -5e-3}, {"end", -0.05}};
    j["static"]["predictor"] = "extrapolate";
  }
  return j.dump();
}

TEST(FemRestart, StaticFootingPushedToFailureContinuesBitForBit) {
  expect_restart_bit_for_bit(fdem::cases::run_fem_case, footing(false).c_str(), 5, 1);
}

TEST(FemRestart, StaticFootingUnderDisplacementControlContinuesBitForBitOnTwoThreads) {
  expect_restart_bit_for_bit(fdem::cases::run_fem_case, footing(true).c_str(), 4, 2);
}

// The shipped disks dropped on a slab (surface coupling), made smaller and faster: disk-edge
// contact history, two DEM substeps per FE step.
std::string slab() {
  Json j = fdem::test::shipped_case("surface_impact");
  j["mesh"]["nx"] = 60;
  j["mesh"]["ny"] = 4;
  j["mesh"]["lx"] = 1.2;
  j["particles"]["lattice"]["nx"] = 8;
  j["particles"]["lattice"]["ny"] = 6;
  j["particles"]["lattice"]["origin"] = Json::array({0.5, 0.02});
  j["gravity"] = Json::array({0, -300});
  j["coupling"]["substeps"] = 2;
  j["time"]["t_end"] = 0.04;
  j["output"]["every"] = 100;
  j["output"]["series_every"] = 10;
  return j.dump();
}

TEST(SurfaceRestart, DisksOnASlabContinueBitForBit) {
  expect_restart_bit_for_bit(fdem::cases::run_surface_case, slab().c_str(), 250, 1);
}

// The slab as a small landslide (cases/landslide): a geostatic start with the base released
// to absorbing dashpots, a settle stage that ends in bonds, a strength-loss trigger and a
// seismic record at the base, the runout measures; checkpoints before and after the end
// of the settle stage.
std::string slide(double settle_t) {
  Json j = Json::parse(slab());
  j["explicit"]["start"] = "geostatic";
  j["explicit"]["rayleigh_alpha"] = 5;
  j["boundary"] = Json::parse(R"([
    { "type": "displacement", "set": "bottom", "component": "y", "value": 0 },
    { "type": "displacement", "set": "bottom", "component": "x", "value": 0,
      "geostatic_only": true },
    { "type": "absorbing", "set": "bottom" }])");
  j["contact"]["bond_normal_strength"] = 0.5;
  j["contact"]["bond_shear_strength"] = 0.5;
  j["settle"] = {{"t", settle_t},
                 {"local_damping", 0.5},
                 {"bond", true},
                 {"kinetic_ratio_max", 1e9},
                 {"basal_friction_deg", 40},
                 {"at_rest", false}};
  j["trigger"] = Json::parse(R"({ "basal_friction_t": [0, 0.01], "basal_friction_deg": [30, 10],
    "seismic_set": "bottom", "acceleration_t": [0, 0.005, 0.01, 0.015],
    "acceleration_x": [0, 30, -30, 0] })");
  j["runout"] = Json::object();
  return j.dump();
}

TEST(SurfaceRestart, LandslideStagesContinueBitForBit) {
  expect_restart_bit_for_bit(fdem::cases::run_surface_case, slide(0.022).c_str(), 300, 1);
  expect_restart_bit_for_bit(fdem::cases::run_surface_case, slide(0.035).c_str(), 300, 1);
}

// What a checkpoint that does not fit is refused with, before any output is written.
std::string refusal(CaseRunner runner, const std::string& text, const std::string& restart,
                    const std::string& tag) {
  RunOptions o = options(text, tag);
  o.restart = restart;
  const std::string e = fdem::test::error_of(runner, fdem::core::load_json_file(o.case_path), o);
  EXPECT_FALSE(fs::exists(o.out_dir)) << tag << ": output written";
  return e;
}

TEST(DemRestart, RefusesACheckpointThatDoesNotFitBeforeAnyWork) {
  const RunOptions first = options(with_checkpoints(kBox, 500), "source");
  ASSERT_EQ(run(fdem::cases::run_dem_case, first), 0);
  const std::string checkpoint = first.out_dir + "/checkpoint.h5";
  // Other disks.
  Json other = Json::parse(kBox);
  other["particles"]["lattice"]["nx"] = 11;
  EXPECT_HAS(refusal(fdem::cases::run_dem_case, other.dump(), checkpoint, "other"),
             "a checkpoint of 120 disks; the case has 110");
  // Not HDF5, truncated.
  const std::string junk = fdem::test::scratch("junk.h5");
  std::ofstream(junk) << "not a checkpoint";
  EXPECT_HAS(refusal(fdem::cases::run_dem_case, kBox, junk, "junk"),
             junk + ": does not open as an HDF5 file");
  const std::string cut = fdem::test::scratch("cut.h5");
  fs::copy_file(checkpoint, cut, fs::copy_options::overwrite_existing);
  fs::resize_file(cut, fs::file_size(cut) / 2);
  EXPECT_HAS(refusal(fdem::cases::run_dem_case, kBox, cut, "cut"),
             cut + ": does not open as an HDF5 file");
  // A run file is not a checkpoint; a missing file.
  EXPECT_HAS(refusal(fdem::cases::run_dem_case, kBox, first.out_dir + "/run.h5", "run"),
             "not a checkpoint of fdem run");
  EXPECT_HAS(refusal(fdem::cases::run_dem_case, kBox, first.out_dir + "/none.h5", "none"),
             "none.h5: no such file");
  // Another format version.
  const std::string future = first.out_dir + "/future.h5";
  fs::copy_file(checkpoint, future);
  fdem::core::H5File(future, fdem::core::H5File::Mode::ReadWrite)
      .attribute("/checkpoint", "format_version", std::int64_t{99});
  EXPECT_HAS(refusal(fdem::cases::run_dem_case, kBox, future, "future"),
             "checkpoint format_version 99");
}

// A static checkpoint for an explicit case and the other way round, a checkpoint for a
// strength reduction, and a damaged static state are refused before any work.
TEST(FemRestart, RefusesACheckpointOfAnotherAnalysisBeforeAnyWork) {
  const RunOptions st = options(with_checkpoints(footing(false).c_str(), 5), "static_source");
  ASSERT_EQ(run(fdem::cases::run_fem_case, st), 0);
  const RunOptions ex = options(with_checkpoints(bar(false).c_str(), 70), "explicit_source");
  ASSERT_EQ(run(fdem::cases::run_fem_case, ex), 0);
  EXPECT_HAS(refusal(fdem::cases::run_fem_case, bar(false), st.out_dir + "/checkpoint.h5",
                     "explicit_from_static"),
             "a checkpoint of a static FE run; ");
  EXPECT_HAS(refusal(fdem::cases::run_fem_case, footing(false), ex.out_dir + "/checkpoint.h5",
                     "static_from_explicit"),
             "a checkpoint of an explicit FE run; ");
  Json other = Json::parse(footing(false));
  other["mesh"]["nx"] = 11;
  EXPECT_HAS(refusal(fdem::cases::run_fem_case, other.dump(), st.out_dir + "/checkpoint.h5",
                     "static_other_mesh"),
             "a checkpoint of a mesh of ");
  Json srm = fdem::core::load_json_file(std::string(FDEM_SOURCE_DIR) + "/cases/fe_slope/case.json");
  EXPECT_HAS(refusal(fdem::cases::run_fem_case, srm.dump(), st.out_dir + "/checkpoint.h5", "srm"),
             "does not continue from a checkpoint");
  // A damaged static state.
  const std::string bad = st.out_dir + "/bad_dt.h5";
  fs::copy_file(st.out_dir + "/checkpoint.h5", bad);
  fdem::core::H5File(bad, fdem::core::H5File::Mode::ReadWrite)
      .attribute("/checkpoint/newton", "next_dt", -1.0);
  EXPECT_HAS(refusal(fdem::cases::run_fem_case, footing(false), bad, "bad_dt"),
             "/checkpoint/newton@next_dt = -1 is not a positive number");
}

}  // namespace
