#include "coupling/fe2/fe2_checkpoint.hpp"

#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/h5_file.hpp"
#include "dem/dem_state_io.hpp"

namespace fdem::fe2 {
namespace {
// The layout of /checkpoint outside the RVE states (those carry dem::kDemStateFormatVersion).
constexpr std::int64_t kCheckpointFormatVersion = 1;
constexpr int kInfoCols = kCheckpointInfoColumns;

// A count stored as a double (an attribute, a dataset value), as an integer: a negative,
// fractional, non-finite or absurd value (a damaged file) is an InputError naming it, not
// a conversion out of range.
long long stored_count(const core::H5File& f, const std::string& name, double v) {
  if (!(v >= 0 && v <= 1e15 && v == std::floor(v)))
    throw InputError(f.path() + ": " + name + " = " + core::fmt(v) + " is not a count");
  return static_cast<long long>(v);
}
long long count_attribute(const core::H5File& f, const char* name) {
  return stored_count(f, std::string("/checkpoint@") + name,
                      f.read_double_attribute("/checkpoint", name));
}

std::vector<fem::MaterialState> read_states(const core::H5File& f, std::size_t np) {
  const auto sig = f.read_doubles("/checkpoint/states/stress");
  const auto eps = f.read_doubles("/checkpoint/states/strain");
  const auto pl = f.read_doubles("/checkpoint/states/plastic_strain");
  const auto eqp = f.read_doubles("/checkpoint/states/eq_plastic_strain");
  const auto slot = f.read_ints("/checkpoint/states/slot");
  const auto regime = f.read_ints("/checkpoint/states/regime");
  if (sig.size() != 4 * np || eps.size() != 4 * np || pl.size() != 4 * np || eqp.size() != np ||
      slot.size() != np || regime.size() != np)
    throw InputError(f.path() + ": /checkpoint/states: datasets of " + std::to_string(np) +
                     " Gauss points expected (n_points)");
  std::vector<fem::MaterialState> states(np);
  for (std::size_t k = 0; k < np; ++k) {
    for (int c = 0; c < 4; ++c) {
      states[k].stress[c] = sig[4 * k + c];
      states[k].strain[c] = eps[4 * k + c];
      states[k].plastic_strain[c] = pl[4 * k + c];
    }
    states[k].eq_plastic_strain = eqp[k];
    states[k].slot = slot[k];
    states[k].regime = static_cast<int>(regime[k]);
  }
  return states;
}

void restore_solver(const core::H5File& f, fem::NewtonSolver& solver, std::size_t np) {
  fem::NewtonState state;
  state.t = f.read_double_attribute("/checkpoint", "t");
  state.next_dt = f.read_double_attribute("/checkpoint", "next_dt");
  state.u = f.read_doubles("/checkpoint/u");
  state.f_int = f.read_doubles("/checkpoint/f_int");
  state.states = read_states(f, np);
  state.du_prev = f.read_doubles("/checkpoint/du_prev");
  state.dt_prev = f.read_double_attribute("/checkpoint", "dt_prev");
  solver.restore(state);
  const auto control = f.read_doubles("/checkpoint/control");
  if (control.size() != 2)
    throw InputError(f.path() + ": dataset /checkpoint/control has " +
                     std::to_string(control.size()) + " values, expected 2");
  solver.restore_control(control[0], control[1]);
}

void restore_rves(const core::H5File& f, RveMaterial& material, std::size_t np,
                  dem::Unversioned unversioned) {
  auto rves = dem::read_dem_states(f, "/checkpoint/rve", unversioned);
  const auto broken = f.read_ints("/checkpoint/rve/broken_bonds");
  const auto info = f.read_doubles("/checkpoint/rve/info");
  if (rves.size() != np || broken.size() != np || info.size() != np * kInfoCols)
    throw InputError(f.path() + ": /checkpoint/rve: datasets of " + std::to_string(np) +
                     " Gauss points expected (n_points)");
  for (std::size_t k = 0; k < np; ++k) {
    if (!material.has(static_cast<std::int64_t>(k))) continue;
    if (rves[k].particles.size() == 0)
      throw InputError(f.path() + ": /checkpoint/rve has no RVE for Gauss point " +
                       std::to_string(k));
    RveSnapshot s;
    s.particles = std::move(rves[k].particles);
    s.h = rves[k].h;
    s.history = std::move(rves[k].history);
    s.broken_bonds = broken[k];
    material.restore(static_cast<std::int64_t>(k), s, checkpoint_point_info(&info[k * kInfoCols]));
  }
}

}  // namespace

void checkpoint_info_row(const RvePointInfo& in, double* row) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) row[3 * a + b] = in.tangent(a, b);
  row[9] = in.coordination;
  row[10] = in.broken_fraction;
  row[11] = in.unbalanced;
  row[12] = in.inertia;
  row[13] = static_cast<double>(in.steps);
  row[14] = in.ok ? (in.loose ? 2.0 : 1.0) : 0.0;
}

RvePointInfo checkpoint_point_info(const double* row) {
  RvePointInfo in;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) in.tangent(a, b) = row[3 * a + b];
  in.coordination = row[9];
  in.broken_fraction = row[10];
  in.unbalanced = row[11];
  in.inertia = row[12];
  in.steps = static_cast<std::int64_t>(row[13]);
  in.ok = row[14] != 0;
  in.loose = row[14] == 2;
  return in;
}

void write_checkpoint(const std::string& path, const fem::NewtonSolver& solver,
                      const RveMaterial& material, const CheckpointCounters& counters) {
  // Written beside and renamed: a stopped run never leaves a half-written checkpoint.
  const std::string tmp = path + ".tmp";
  {
    core::H5File f(tmp, core::H5File::Mode::Create);
    const auto states = solver.states();
    const std::uint64_t np = states.size();
    f.attribute("/checkpoint", "t", solver.time());
    f.attribute("/checkpoint", "next_dt", solver.next_dt());
    f.attribute("/checkpoint", "step", static_cast<std::int64_t>(counters.step));
    const std::vector<double> settles{static_cast<double>(counters.settle_events)};
    f.write("/checkpoint/settle_events", settles, {1});
    f.attribute("/checkpoint", "n_points", static_cast<std::int64_t>(np));
    f.attribute("/checkpoint", "format_version", kCheckpointFormatVersion);
    const auto u = solver.displacement();
    f.write("/checkpoint/u", u, {u.size()});
    const auto fi = solver.internal_force();
    f.write("/checkpoint/f_int", fi, {fi.size()});
    const auto du = solver.previous_increment();  // the extrapolating predictor's input
    f.write("/checkpoint/du_prev", du, {du.size()});
    f.attribute("/checkpoint", "dt_prev", solver.previous_dt());
    const std::vector<double> control{solver.next_dq(),
                                      solver.previous_dq()};  // displacement control
    f.write("/checkpoint/control", control, {control.size()});
    std::vector<double> sig, eps, pl, eqp;
    std::vector<std::int64_t> slot, regime;
    for (const auto& s : states) {
      for (int c = 0; c < 4; ++c) {
        sig.push_back(s.stress[c]);
        eps.push_back(s.strain[c]);
        pl.push_back(s.plastic_strain[c]);
      }
      eqp.push_back(s.eq_plastic_strain);
      slot.push_back(s.slot);
      regime.push_back(s.regime);
    }
    f.write("/checkpoint/states/stress", sig, {np, 4});
    f.write("/checkpoint/states/strain", eps, {np, 4});
    f.write("/checkpoint/states/plastic_strain", pl, {np, 4});
    f.write("/checkpoint/states/eq_plastic_strain", eqp, {np});
    f.write("/checkpoint/states/slot", slot, {np});
    f.write("/checkpoint/states/regime", regime, {np});
    dem::DemStateWriter rves;
    std::vector<std::int64_t> broken;
    std::vector<double> info;
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(np); ++k) {
      if (!material.has(k)) {
        rves.add_empty();
        broken.push_back(0);
        info.insert(info.end(), kInfoCols, 0.0);
        continue;
      }
      const RveSnapshot s = material.converged_snapshot(k);
      rves.add(s.particles, s.h, s.history);
      broken.push_back(s.broken_bonds);
      double row[kInfoCols];
      checkpoint_info_row(material.converged_info(k), row);
      info.insert(info.end(), row, row + kInfoCols);
    }
    rves.write(f, "/checkpoint/rve");
    f.write("/checkpoint/rve/broken_bonds", broken, {np});
    f.write("/checkpoint/rve/info", info, {np, kInfoCols});
    f.close();
  }
  std::filesystem::rename(tmp, path);
}

namespace {
// Opens a checkpoint for reading; a missing or unreadable file is an InputError.
std::unique_ptr<core::H5File> open_checkpoint(const std::string& path, const std::string& where) {
  if (!std::filesystem::exists(path))
    throw InputError(where + ": checkpoint file '" + path + "' does not exist");
  std::unique_ptr<core::H5File> fp;
  try {
    fp = std::make_unique<core::H5File>(path, core::H5File::Mode::Read);
  } catch (const std::exception& e) {
    throw InputError(where + ": '" + path +
                     "' is not an HDF5 file (or it is truncated or corrupt): " + e.what());
  }
  if (!fp->exists("/checkpoint/u"))
    throw InputError(where + ": '" + path + "' is not an FE2 checkpoint (no /checkpoint/u)");
  return fp;
}

// Checkpoints written before format_version existed have the layout of version 1.
constexpr auto kUnversioned = dem::Unversioned::SameLayout;

void expect_size(const core::H5File& f, const std::string& dataset, std::size_t got,
                 std::size_t expected, const std::string& of) {
  if (got != expected)
    throw InputError(f.path() + ": dataset " + dataset + " has " + std::to_string(got) +
                     " values, expected " + std::to_string(expected) + " (" + of + ")");
}

void check_layout(const core::H5File& f, std::size_t n_dofs, std::size_t np) {
  dem::check_format_version(f, "/checkpoint", kCheckpointFormatVersion, kUnversioned,
                            "an FE2 checkpoint");
  for (const char* a : {"t", "next_dt", "step", "n_points", "dt_prev"})
    if (!f.has_attribute("/checkpoint", a))
      throw InputError(f.path() + ": /checkpoint has no attribute " + a);
  const auto n = static_cast<std::size_t>(count_attribute(f, "n_points"));
  count_attribute(f, "step");
  if (n != np)
    throw InputError("checkpoint '" + f.path() + "' has " + std::to_string(n) +
                     " Gauss points, the case has " + std::to_string(np));
  const std::string dofs = "the case's mesh has " + std::to_string(n_dofs) + " dofs";
  for (const char* d : {"/checkpoint/u", "/checkpoint/f_int", "/checkpoint/du_prev"})
    expect_size(f, d, f.read_doubles(d).size(), n_dofs, dofs);
  expect_size(f, "/checkpoint/control", f.read_doubles("/checkpoint/control").size(), 2, "2");
  const auto settles = f.read_doubles("/checkpoint/settle_events");
  expect_size(f, "/checkpoint/settle_events", settles.size(), 1, "1");
  if (stored_count(f, "/checkpoint/settle_events", settles[0]) > 1000000000)
    throw InputError(f.path() + ": /checkpoint/settle_events is not a count of settle events");
  const std::string points = std::to_string(np) + " Gauss points";
  for (const char* d : {"stress", "strain", "plastic_strain"})
    expect_size(f, std::string("/checkpoint/states/") + d,
                f.read_doubles(std::string("/checkpoint/states/") + d).size(), 4 * np, points);
  expect_size(f, "/checkpoint/states/eq_plastic_strain",
              f.read_doubles("/checkpoint/states/eq_plastic_strain").size(), np, points);
  for (const char* d : {"slot", "regime"})
    expect_size(f, std::string("/checkpoint/states/") + d,
                f.read_ints(std::string("/checkpoint/states/") + d).size(), np, points);
  // The RVE states: their index and per-point datasets, not their disks.
  dem::check_format_version(f, "/checkpoint/rve", dem::kDemStateFormatVersion, kUnversioned,
                            "a DEM state");
  expect_size(f, "/checkpoint/rve/particle_offset",
              f.read_ints("/checkpoint/rve/particle_offset").size(), np + 1, points + " + 1");
  expect_size(f, "/checkpoint/rve/broken_bonds", f.read_ints("/checkpoint/rve/broken_bonds").size(),
              np, points);
  expect_size(f, "/checkpoint/rve/info", f.read_doubles("/checkpoint/rve/info").size(),
              np * kInfoCols, points);
  for (const char* d : {"particle_id", "particle_data", "history_offset", "cell"})
    if (!f.exists(std::string("/checkpoint/rve/") + d))
      throw InputError(f.path() + ": dataset /checkpoint/rve/" + d + " not found");
}
}  // namespace

void check_checkpoint(const std::string& path, std::size_t n_dofs, std::size_t n_points,
                      const std::string& where) {
  const auto fp = open_checkpoint(path, where);
  try {
    check_layout(*fp, n_dofs, n_points);
  } catch (const std::exception& e) {  // an HDF5 read failure of a damaged file included
    const bool unversioned = !fp->has_attribute("/checkpoint", "format_version");
    throw InputError(
        where + ": " + e.what() +
        (unversioned ? " (a checkpoint without format_version, written by an older fdem)" : ""));
  }
}

CheckpointCounters read_checkpoint(const std::string& path, fem::NewtonSolver& solver,
                                   RveMaterial& material, const std::string& where) {
  const auto fp = open_checkpoint(path, where);
  const core::H5File& f = *fp;
  const auto unversioned = kUnversioned;
  std::int64_t version = -1;
  try {
    version = dem::check_format_version(f, "/checkpoint", kCheckpointFormatVersion, unversioned,
                                        "an FE2 checkpoint");
    const auto np = static_cast<std::size_t>(count_attribute(f, "n_points"));
    if (np != solver.states().size())
      throw InputError("checkpoint '" + path + "' has " + std::to_string(np) +
                       " Gauss points, the case has " + std::to_string(solver.states().size()));
    CheckpointCounters counters;
    counters.step = count_attribute(f, "step");
    const auto settles = f.read_doubles("/checkpoint/settle_events");
    if (settles.size() != 1 ||
        stored_count(f, "/checkpoint/settle_events", settles[0]) > 1000000000)
      throw InputError(f.path() + ": /checkpoint/settle_events is not one count of settle events");
    counters.settle_events = static_cast<int>(settles[0]);
    restore_solver(f, solver, np);
    restore_rves(f, material, np, unversioned);
    return counters;
  } catch (const InputError& e) {
    // (the oldest checkpoints lack datasets that came later: they cannot be continued)
    throw InputError(
        where + ": " + e.what() +
        (version == 0 ? " (a checkpoint without format_version, written by an older fdem)" : ""));
  }
}

}  // namespace fdem::fe2
