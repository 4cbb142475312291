#include "cases/landslide_stages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"
#include "dem/packing.hpp"

namespace fdem::cases {
namespace fs = std::filesystem;
using core::Range;
using core::Section;

namespace {
// An acceleration record file: t a_x [a_y] per line.
void read_record(Section& s, const std::string& name, LandslideSpec& c) {
  const fs::path path = fs::path(s.file()).parent_path() / name;
  std::ifstream in(path);
  if (!in) s.fail("acceleration_file", "cannot open " + path.string());
  std::string line;
  int row = 0, cols = 0;
  while (std::getline(in, line)) {
    ++row;
    line = line.substr(0, line.find('#'));
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    std::vector<double> v;
    double x = 0;
    while (ls >> x) v.push_back(x);
    if (!ls.eof() || (v.empty() && line.find_first_not_of(" \t\r") != std::string::npos))
      s.fail("acceleration_file",
             path.string() + " line " + std::to_string(row) + ": not a row of numbers");
    if (v.empty()) continue;
    if (cols == 0) cols = static_cast<int>(v.size());
    if ((cols != 2 && cols != 3) || static_cast<int>(v.size()) != cols)
      s.fail("acceleration_file", path.string() + " line " + std::to_string(row) +
                                      ": expected 2 or 3 columns (t a_x [a_y]) on every row");
    c.acc_t.push_back(v[0]);
    c.acc_x.push_back(v[1]);
    if (cols == 3) c.acc_y.push_back(v[2]);
  }
  if (c.acc_t.size() < 2) s.fail("acceleration_file", path.string() + ": fewer than 2 rows");
  if (c.acc_t.front() < 0) s.fail("acceleration_file", path.string() + ": negative time");
}

// trigger (b): an acceleration record at the FE base.
void read_seismic(Section& s, LandslideSpec& c) {
  if (!s.has("seismic_set") && !s.describing()) return;
  c.seismic_set = s.text("seismic_set", std::nullopt,
                         "seismic trigger: edge set of the FE base, declared absorbing in "
                         "boundary, through whose dashpots the record enters (docs/theory.md "
                         "eq. 3.35; the vertical components of a set held in y do not move)");
  if (s.has("acceleration_file") || s.describing()) {
    const std::string file = s.text("acceleration_file", std::nullopt,
                                    "the record as a text file (relative to the case file): "
                                    "columns t (s, after the settle stage), a_x, optionally a_y "
                                    "(m/s^2), separated by blanks or commas; # starts a comment; "
                                    "replaces acceleration_t, _x, _y");
    if (!s.describing()) read_record(s, file, c);
  }
  if (!s.has("acceleration_file") || s.describing()) {
    c.acc_t = s.real_list("acceleration_t", 2, Range::non_negative(), "s",
                          "times of the record after the settle stage, increasing");
    c.acc_x = s.real_list("acceleration_x", 2, Range::any(), "m/s^2",
                          "outcrop acceleration, horizontal, at those times (the motion of the "
                          "free surface of the rock without the model: twice the incident "
                          "wave); zero before the first time and after the last");
    if (s.has("acceleration_y") || s.describing())
      c.acc_y = s.real_list("acceleration_y", 2, Range::any(), "m/s^2",
                            "outcrop acceleration, vertical (default: none)");
  }
  if (s.describing()) return;
  if (c.acc_x.size() != c.acc_t.size())
    s.fail("acceleration_x", "must have as many entries as acceleration_t");
  if (!c.acc_y.empty() && c.acc_y.size() != c.acc_t.size())
    s.fail("acceleration_y", "must have as many entries as acceleration_t");
  for (std::size_t k = 1; k < c.acc_t.size(); ++k)
    if (!(c.acc_t[k] > c.acc_t[k - 1])) s.fail("acceleration_t", "times must increase strictly");
}
}  // namespace

fem::GroundMotion seismic_ground_motion(const LandslideSpec& spec, std::vector<fem::Edge> edges) {
  fem::GroundMotion g;
  g.edges = std::move(edges);
  // The record is zero before its first time and after its last.
  auto velocity = [&](const std::vector<double>& a) {
    std::vector<double> t{0.0}, v{0.0};
    for (std::size_t k = 0; k < spec.acc_t.size(); ++k) {
      if (spec.acc_t[k] > 0) {
        t.push_back(spec.acc_t[k]);
        v.push_back(a[k]);
      } else {
        v[0] = a[k];
      }
    }
    if (spec.acc_t.front() > 0) {  // zero up to the first time, then the record
      t.insert(t.begin() + 1, spec.acc_t.front() * (1 - 1e-12));
      v.insert(v.begin() + 1, 0.0);
    }
    t.push_back(t.back() * (1 + 1e-12) + 1e-12);  // zero after the record
    v.push_back(0.0);
    return fem::TimeFunction::integrated(fem::TimeFunction::table(t, v), spec.settle.t);
  };
  g.vx = velocity(spec.acc_x);
  if (!spec.acc_y.empty()) g.vy = velocity(spec.acc_y);
  return g;
}

// settle, trigger, runout: the stages and measures of a landslide (cases/landslide).
void read_landslide_sections(Section& root, LandslideSpec& c) {
  {
    Section s = root.child(
        "settle", false,
        "a first stage that settles the disks (and the FE) under gravity with strong damping; "
        "the trigger and the runout measures start at its end");
    auto& st = c.settle;
    st.t = s.real("t", 0.0, Range::non_negative(), "s", "length of the stage (0: none)");
    st.local_damping = s.real("local_damping", 0.7, Range::half_open(0, 1), "",
                              "Cundall local damping of the disks during the stage (after it: "
                              "dem.local_damping)");
    st.bond = s.boolean("bond", false,
                        "at its end, bond every touching disk pair (needs contact bond strengths)");
    st.bond_gap = s.real("bond_gap_tolerance", 0.01, Range::non_negative(), "",
                         "pairs whose gap is below this fraction of the smaller radius get bonded");
    st.kinetic_ratio_max =
        s.real("kinetic_ratio_max", 1e-6, Range::positive(), "",
               "at its end the kinetic energy (FE + DEM) must be below this fraction of the "
               "disks' potential energy above their lowest point, or the run stops (exit 2)");
    st.at_rest = s.boolean("at_rest", true,
                           "at its end, set the disk velocities to zero: a granular mass near "
                           "its angle of repose keeps creeping under damping; the kinetic energy "
                           "removed is reported (/meta settle_kinetic_removed)");
    st.basal_friction_deg =
        s.real("basal_friction_deg", -1.0, Range::closed(-1, 89), "deg",
               "disk-edge friction angle during the stage (a mass that would creep at its "
               "in-situ friction is held while it settles); -1: the trigger's first angle, or "
               "coupling.contact.mu");
    st.save_packing = s.text("save_packing", "",
                             "packing file written at its end (relative to the output folder; "
                             "particles.source = file starts a later run from it)");
    s.finish();
  }
  {
    Section s = root.child("trigger", false,
                           "strength loss: the disk-edge friction angle against the time after "
                           "the settle stage (piecewise linear, constant beyond the ends)");
    if (s.has("basal_friction_t") || s.describing()) {
      c.friction_t = s.real_list("basal_friction_t", 1, Range::non_negative(), "s",
                                 "times after the settle stage, increasing");
      c.friction_deg = s.real_list("basal_friction_deg", 1, Range::closed(0, 89), "deg",
                                   "friction angle of coupling.contact at those times "
                                   "(replaces coupling.contact.mu = tan angle)");
      if (!s.describing()) {
        if (c.friction_deg.size() != c.friction_t.size())
          s.fail("basal_friction_deg", "must have as many entries as basal_friction_t");
        for (std::size_t k = 1; k < c.friction_t.size(); ++k)
          if (!(c.friction_t[k] > c.friction_t[k - 1]))
            s.fail("basal_friction_t", "times must increase strictly");
      }
    }
    read_seismic(s, c);
    s.finish();
  }
  c.runout = root.has("runout") || root.describing();
  {
    Section s = root.child("runout", false,
                           "runout measures in /series (front, centre of mass, kinetic energy, "
                           "energy since the settle stage) and the deposit profile in /final");
    c.downslope = s.vec2("downslope", Vec2(1, 0), Range::any(), "",
                         "direction the front is measured along (normalised)");
    if (!s.describing() && !(c.downslope.norm() > 0)) s.fail("downslope", "must not be zero");
    c.deposit_bin = s.real("deposit_bin", 0.0, Range::non_negative(), "m",
                           "bin width of the deposit profile; 0: the mean disk diameter");
    s.finish();
  }
}

LandslideStages::LandslideStages(const LandslideSpec& spec, dem::DemSystem& dem,
                                 coupling::SurfaceCoupling& cp, double run_local_damping, double dt,
                                 std::string out_dir, std::string label)
    : spec_(spec),
      dem_(dem),
      cp_(cp),
      run_damping_(run_local_damping),
      settle_steps_(std::llround(spec.settle.t / dt)),
      out_dir_(std::move(out_dir)),
      label_(std::move(label)) {
  if (!spec.friction_t.empty()) {
    std::vector<double> mu;
    for (double deg : spec.friction_deg) mu.push_back(std::tan(deg * std::acos(-1.0) / 180));
    friction_ = fem::TimeFunction::table(spec.friction_t, mu);
  }
  const auto& p = dem.particles;
  double d = 0;
  for (double r : p.r) d += 2 * r;
  bin_ = spec.deposit_bin > 0 ? spec.deposit_bin
                              : d / static_cast<double>(std::max<std::size_t>(1, p.size()));
}

double LandslideStages::kinetic() const {
  const auto e = cp_.energies();
  return e.fe.kinetic + e.dem.kinetic;
}

double LandslideStages::friction_mu() const {
  return friction_.value(std::max(0.0, cp_.time() - spec_.settle.t));
}

void LandslideStages::start(core::H5File& h5) {
  run_mu_ = cp_.friction();
  if (spec_.settle.t > 0) {
    dem_.local_damping = spec_.settle.local_damping;
    if (spec_.settle.basal_friction_deg >= 0)
      cp_.set_friction(std::tan(spec_.settle.basal_friction_deg * std::acos(-1.0) / 180));
    else if (!spec_.friction_t.empty())
      cp_.set_friction(friction_mu());
  } else {
    end_settle(h5);
  }
}

void LandslideStages::before_step() {
  if (!settled_) return;
  cp_.set_friction(spec_.friction_t.empty() ? run_mu_ : friction_mu());
}

void LandslideStages::after_step(core::H5File& h5) {
  if (!settled_ && cp_.steps() >= settle_steps_) end_settle(h5);
}

void LandslideStages::end_settle(core::H5File& h5) {
  settled_ = true;
  t_settled_ = cp_.time();
  dem_.local_damping = run_damping_;
  cp_.set_friction(spec_.friction_t.empty() ? run_mu_ : friction_mu());
  const auto& p = dem_.particles;
  // Potential energy in play: the disks' weight above their lowest point.
  double y_low = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) y_low = std::min(y_low, p.y[i] - p.r[i]);
  x_ref_ = Vec2(0, y_low);
  const RunoutState r = measure_runout(dem_, spec_.downslope, dem_.gravity, x_ref_);
  com0_ = r.com;
  const double ke_before = kinetic();
  const double fs = basal_safety_factor();
  if (spec_.settle.t > 0 && spec_.settle.at_rest) {
    auto& q = dem_.particles;
    std::fill(q.vx.begin(), q.vx.end(), 0.0);
    std::fill(q.vy.begin(), q.vy.end(), 0.0);
    std::fill(q.omega.begin(), q.omega.end(), 0.0);
  }
  ke_settled_ = kinetic();
  const double ratio = ke_settled_ / std::max(r.potential, 1e-300);
  std::int64_t bonds = 0;
  if (spec_.settle.bond) bonds = dem_.bond_contacts(spec_.settle.bond_gap);
  const auto e = cp_.energies();
  work_in0_ = e.work_in();
  balance0_ = e.balance_error();
  initial_ = deposit_profile(p, bin_);
  h5.attribute("/meta", "settle_end_time", t_settled_);
  h5.attribute("/meta", "settle_kinetic", ke_settled_);
  h5.attribute("/meta", "settle_potential", r.potential);
  h5.attribute("/meta", "settle_kinetic_ratio", ratio);
  h5.attribute("/meta", "settle_kinetic_removed", ke_before - ke_settled_);
  h5.attribute("/meta", "settle_bonds", bonds);
  h5.attribute("/meta", "basal_fs", fs);
  std::fprintf(stderr,
               "[%s] start of the run at t = %.4g s: kinetic energy %.3g J/m = %.3g of the "
               "potential energy %.3g J/m (limit %.3g; %.3g J/m = %.3g of it removed by "
               "settle.at_rest); %lld bonds made\n",
               label_.c_str(), t_settled_, ke_settled_, ratio, r.potential,
               spec_.settle.kinetic_ratio_max, ke_before - ke_settled_,
               (ke_before - ke_settled_) / std::max(r.potential, 1e-300),
               static_cast<long long>(bonds));
  std::fprintf(stderr,
               "[%s] basal factor of safety at the start of the run: %.4g (friction %.4g times "
               "the normal forces over the tangential forces of the disk-edge contacts)\n",
               label_.c_str(), fs, cp_.friction());
  if (spec_.settle.t > 0 && !(ratio <= spec_.settle.kinetic_ratio_max))
    throw RunError("at the end of the settle stage (t = " + core::fmt(t_settled_) +
                   " s) the kinetic energy is " + core::fmt(ratio) +
                   " of the potential energy, above settle.kinetic_ratio_max = " +
                   core::fmt(spec_.settle.kinetic_ratio_max) +
                   ": lengthen settle.t or raise settle.local_damping");
  if (!spec_.settle.save_packing.empty()) {
    const std::string file = (fs::path(out_dir_) / spec_.settle.save_packing).string();
    dem::save_packing(dem_, file);
    std::fprintf(stderr, "[%s] settled packing saved to %s\n", label_.c_str(), file.c_str());
  }
}

void LandslideStages::series(coupling::SurfaceOutput& out) const {
  const RunoutState r = measure_runout(dem_, spec_.downslope, dem_.gravity, x_ref_);
  const auto e = cp_.energies();
  const bool s = settled_;
  const std::pair<const char*, double> row[] = {
      {"stage", s ? 1.0 : 0.0},
      {"basal_mu", cp_.friction()},
      {"kinetic", kinetic()},
      {"front", r.front},
      {"cluster", static_cast<double>(r.cluster)},
      {"com_x", r.com.x()},
      {"com_y", r.com.y()},
      {"com_dx", s ? r.com.x() - com0_.x() : 0.0},
      {"com_dy", s ? r.com.y() - com0_.y() : 0.0},
      {"com_vx", r.com_velocity.x()},
      {"com_vy", r.com_velocity.y()},
      // Energy since the end of the settle stage: the work supplied (gravity on the disks
      // and the FE, supports) and the change of the balance error.
      {"run_work_in", s ? e.work_in() - work_in0_ : 0.0},
      {"run_balance_error", s ? e.balance_error() - balance0_ : 0.0},
  };
  for (const auto& [name, v] : row) out.series(name, v);
}

// F = mu sum f_n / sum |f_t| over the disk-edge contacts (docs/theory.md §7, eq. 7.3): the
// factor the basal friction could be divided by before the base, loaded as it is, is at its
// limit everywhere; a limit-equilibrium measure of the base, blind to the mass's own
// strength (bonds, interlocking).
double LandslideStages::basal_safety_factor() const {
  double fn = 0, ft = 0;
  for (const auto& c : cp_.contacts()) {
    fn += std::max(0.0, c.fn);
    ft += std::abs(c.ft);
  }
  return ft > 0 ? cp_.friction() * fn / ft : std::numeric_limits<double>::infinity();
}

void LandslideStages::check_onset(core::H5File& h5) {
  if (onset_ || !settled_ || spec_.friction_t.size() < 2) return;
  const auto& p = dem_.particles;
  Vec2 mv = Vec2::Zero();
  double m = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mv += p.m[i] * Vec2(p.vx[i], p.vy[i]);
    m += p.m[i];
  }
  if (!(mv.norm() > 0.05 * m)) return;
  onset_ = true;
  // Strength reduction by the trigger: F = mu(start of the trigger) / mu(onset).
  const double fs = friction_.value(0.0) / cp_.friction();
  h5.attribute("/meta", "onset_time", cp_.time());
  h5.attribute("/meta", "onset_basal_mu", cp_.friction());
  h5.attribute("/meta", "basal_fs_onset", fs);
  std::fprintf(stderr,
               "[%s] the mass moves (centre of mass at 0.05 m/s) at t = %.4g s, basal friction "
               "%.4g: factor of safety by the strength loss %.4g (an upper bound: the mass "
               "accelerates from rest while the friction still falls)\n",
               label_.c_str(), cp_.time(), cp_.friction(), fs);
}

bool LandslideStages::stop_reached(core::H5File& h5) {
  check_onset(h5);
  if (!settled_ || !(spec_.stop_kinetic_fraction > 0)) return false;
  const double ke = kinetic();
  ke_peak_ = std::max(ke_peak_, ke);
  const bool moved = ke_peak_ > 100 * ke_settled_ && ke_peak_ > 0;
  if (!moved || !(ke < spec_.stop_kinetic_fraction * ke_peak_)) return false;
  h5.attribute("/meta", "stop_reason",
               std::string("kinetic energy below stop_kinetic_fraction of its peak"));
  h5.attribute("/meta", "stop_time", cp_.time());
  h5.attribute("/meta", "kinetic_peak", ke_peak_);
  std::fprintf(stderr,
               "[%s] stop at t = %.4g s: kinetic energy %.3g J/m below %.3g of its peak %.3g J/m\n",
               label_.c_str(), cp_.time(), ke, spec_.stop_kinetic_fraction, ke_peak_);
  return true;
}

void LandslideStages::write_state(core::H5File& f, const std::string& g) const {
  const std::vector<double> v = {settled_ ? 1.0 : 0.0,
                                 t_settled_,
                                 ke_settled_,
                                 ke_peak_,
                                 work_in0_,
                                 balance0_,
                                 run_mu_,
                                 com0_.x(),
                                 com0_.y(),
                                 x_ref_.x(),
                                 x_ref_.y(),
                                 onset_ ? 1.0 : 0.0};
  f.write(g + "/scalars", v, {v.size()});
  f.write(g + "/initial_x", initial_.x, {initial_.x.size()});
  f.write(g + "/initial_top", initial_.top, {initial_.top.size()});
}

void LandslideStages::restore(const core::H5File& f, const std::string& g) {
  const auto v = f.read_doubles_exactly(g + "/scalars", 12);
  settled_ = v[0] != 0;
  t_settled_ = v[1];
  ke_settled_ = v[2];
  ke_peak_ = v[3];
  work_in0_ = v[4];
  balance0_ = v[5];
  run_mu_ = v[6];
  com0_ = Vec2(v[7], v[8]);
  x_ref_ = Vec2(v[9], v[10]);
  onset_ = v[11] != 0;
  initial_.x = f.read_doubles(g + "/initial_x");
  initial_.top = f.read_doubles(g + "/initial_top");
  if (!settled_) {  // the settle stage's damping and friction, as start() set them
    dem_.local_damping = spec_.settle.local_damping;
    if (spec_.settle.basal_friction_deg >= 0)
      cp_.set_friction(std::tan(spec_.settle.basal_friction_deg * std::acos(-1.0) / 180));
    else if (!spec_.friction_t.empty())
      cp_.set_friction(friction_mu());
    return;
  }
  dem_.local_damping = run_damping_;
  cp_.set_friction(spec_.friction_t.empty() ? run_mu_ : friction_mu());
}

void LandslideStages::finish(core::H5File& h5) const {
  if (!spec_.runout) return;
  const DepositProfile now = deposit_profile(dem_.particles, bin_);
  auto put = [&](const std::string& name, const std::vector<double>& v) {
    h5.write("/final/" + name, v, {static_cast<std::uint64_t>(v.size())});
  };
  put("initial_x", initial_.x);
  put("initial_top", initial_.top);
  put("deposit_x", now.x);
  put("deposit_top", now.top);
  const RunoutState r = measure_runout(dem_, spec_.downslope, dem_.gravity, x_ref_);
  h5.attribute("/final", "front", r.front);
  h5.attribute("/final", "com_dx", r.com.x() - com0_.x());
  h5.attribute("/final", "com_dy", r.com.y() - com0_.y());
}

}  // namespace fdem::cases
