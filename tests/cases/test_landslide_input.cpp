// Bad seismic and geostatic input of a landslide case is refused before any work, naming
// the field (cases/landslide, docs/case_reference.md).
#include "tests/cases/surface_case_runner.hpp"

namespace fdem::coupling::test {
namespace {

void expect_error(const std::function<void(core::Json&)>& edit, const std::string& field) {
  const std::string e = error_of("landslide", edit);
  EXPECT_NE(e.find(field), std::string::npos) << e;
}

TEST(LandslideInput, SeismicSetMustBeAbsorbing) {
  expect_error(
      [](core::Json& j) {
        j["trigger"]["seismic_set"] = "base";
        j["trigger"]["acceleration_t"] = {0, 1};
        j["trigger"]["acceleration_x"] = {0, 0};
      },
      "$.trigger.seismic_set");
}

TEST(LandslideInput, RecordFileMustExistAndTimesMustIncrease) {
  expect_error(
      [](core::Json& j) {
        j["boundary"].push_back({{"type", "absorbing"}, {"set", "base"}});
        j["trigger"]["seismic_set"] = "base";
        j["trigger"]["acceleration_file"] = "no_such_record.txt";
      },
      "acceleration_file");
  expect_error(
      [](core::Json& j) {
        j["boundary"].push_back({{"type", "absorbing"}, {"set", "base"}});
        j["trigger"]["seismic_set"] = "base";
        j["trigger"]["acceleration_t"] = {0, 1, 1};
        j["trigger"]["acceleration_x"] = {0, 1, 0};
      },
      "acceleration_t");
}

TEST(LandslideInput, GeostaticOnlyNeedsAGeostaticStart) {
  expect_error([](core::Json& j) { j["boundary"][0]["geostatic_only"] = true; }, "explicit.start");
}

}  // namespace
}  // namespace fdem::coupling::test
