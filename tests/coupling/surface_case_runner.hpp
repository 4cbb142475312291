#pragma once
// Running the shipped surface-coupled cases (and edited copies) from the tests.
#include <gtest/gtest.h>

#include <functional>
#include <fstream>
#include <sstream>
#include <string>

#include <omp.h>
#include <unistd.h>

#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "core/h5_file.hpp"

namespace fdem::coupling::test {

inline const std::string kCases = std::string(FDEM_SOURCE_DIR) + "/cases/";

// A scratch path unique to this test and process (ctest -j and other build trees run the
// same tests concurrently).
inline std::string scratch(const std::string& name) {
  const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "/fdem_surface_" + std::to_string(::getpid()) + "_" + t->name() + "_" + name;
}

// Runs an edited copy of cases/<base>/case.json (written to scratch; a relative mesh file
// is made absolute so it still resolves) on `threads` threads (results do not depend on
// it; one thread keeps the tests fast on a shared machine). Returns run.h5 of the output.
inline std::string run_edited(const std::string& base, const std::function<void(core::Json&)>& edit,
                              int expected_rc = 0, int threads = 1) {
  omp_set_num_threads(threads);
  core::Json j = core::load_json_file(kCases + base + "/case.json");
  if (j["mesh"].contains("file")) j["mesh"]["file"] = kCases + base + "/" + j["mesh"]["file"].get<std::string>();
  edit(j);
  const std::string path = scratch(base + ".json");
  std::ofstream(path) << j.dump(1);
  cases::RunOptions o;
  o.case_path = path;
  o.case_text = j.dump(1);
  o.out_dir = scratch(base);
  o.progress = false;
  o.threads = threads;
  EXPECT_EQ(cases::run_surface_case(j, o), expected_rc);
  return o.out_dir + "/run.h5";
}

// The InputError message of an edited case ("" if it ran).
inline std::string error_of(const std::string& base, const std::function<void(core::Json&)>& edit) {
  try {
    run_edited(base, edit);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_HAS(s, sub) EXPECT_NE((s).find(sub), std::string::npos) << (s)

}  // namespace fdem::coupling::test
