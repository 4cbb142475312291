#pragma once
// The stages of a landslide run (docs/theory.md §7) on the surface-coupled loop
// (cases/surface_case.cpp):
//   settle    t in [0, t_s]: the disks settle on the FE surface with strong local damping
//             (the FE with its Rayleigh damping); at t_s the kinetic energy is checked
//             against the disks' potential energy, bonds are made, a packing may be saved;
//   trigger   strength loss: the disk-edge friction angle phi(t - t_s) from a table,
//             mu = tan phi;
//   measures  front, centre of mass, kinetic energy and the energy ledger since t_s
//             (runout.hpp), the deposit profile at the end;
//   stop      once the kinetic energy fell below a fraction of its peak.
#include <cstdint>
#include <string>
#include <vector>

#include "cases/runout.hpp"
#include "core/h5_file.hpp"
#include "core/params.hpp"
#include "coupling/surface_coupling.hpp"
#include "coupling/surface_output.hpp"
#include "fem/loads.hpp"
#include "fem/time_function.hpp"

namespace fdem::cases {

struct SettleSpec {
  double t = 0;  // 0: no settle stage
  double local_damping = 0.7;
  bool bond = false;
  double bond_gap = 0.01;
  double kinetic_ratio_max = 1e-6;
  bool at_rest = true;             // zero the disk velocities at the end
  double basal_friction_deg = -1;  // < 0: the trigger's first angle (or coupling.contact.mu)
  std::string save_packing;        // relative to the output folder
};

struct LandslideSpec {
  SettleSpec settle;
  std::vector<double> friction_t, friction_deg;  // basal friction angle vs time after settle
  // Seismic trigger: outcrop acceleration record vs time after settle on an absorbing set.
  std::string seismic_set;
  std::vector<double> acc_t, acc_x, acc_y;
  double stop_kinetic_fraction = 0;  // read with the "time" section
  bool runout = false;
  Vec2 downslope{1, 0};
  double deposit_bin = 0;  // 0: mean disk diameter
  bool active() const {
    return settle.t > 0 || !friction_t.empty() || !seismic_set.empty() || runout ||
           stop_kinetic_fraction > 0;
  }
};

// Declares and reads the sections settle, trigger and runout.
void read_landslide_sections(core::Section& root, LandslideSpec& spec);

// The seismic trigger as a ground motion of its absorbing edges (docs/theory.md eq. 3.35):
// the outcrop velocity, integral of the record, from the end of the settle stage on.
fem::GroundMotion seismic_ground_motion(const LandslideSpec& spec, std::vector<fem::Edge> edges);

class LandslideStages {
 public:
  // run_local_damping: dem.local_damping after the settle stage; dt: the FE step.
  LandslideStages(const LandslideSpec& spec, dem::DemSystem& dem, coupling::SurfaceCoupling& cp,
                  double run_local_damping, double dt, std::string out_dir, std::string label);
  // Before the first step (after prepare and the start bonds): the settle damping, the
  // friction at the trigger's start; without a settle stage the trigger starts at once.
  void start(core::H5File& h5);
  // Before each FE step: the friction of the trigger.
  void before_step();
  // After each FE step: ends the settle stage when its time is reached (RunError if the
  // kinetic energy is then above settle.kinetic_ratio_max of the potential energy).
  void after_step(core::H5File& h5);
  // The landslide columns of a /series row.
  void series(coupling::SurfaceOutput& out) const;
  // After a series row: true once the stop criterion is met (the reason goes to /meta).
  bool stop_reached(core::H5File& h5);
  // /final: the deposit profile at the end of the settle stage and now.
  void finish(core::H5File& h5) const;
  // Checkpoints (fdem run --restart): the stage, the references of the measures, the peak
  // kinetic energy; restore() replaces start() and sets the damping and friction of the
  // stage reached.
  void write_state(core::H5File& f, const std::string& group) const;
  void restore(const core::H5File& f, const std::string& group);

 private:
  void end_settle(core::H5File& h5);
  // Factor of safety of the base at the end of the settle stage (limit equilibrium).
  double basal_safety_factor() const;
  // Strength loss: the friction at which the mass starts to move (/meta basal_fs_onset).
  void check_onset(core::H5File& h5);
  double kinetic() const;
  double friction_mu() const;

  const LandslideSpec& spec_;
  dem::DemSystem& dem_;
  coupling::SurfaceCoupling& cp_;
  double run_damping_;
  std::int64_t settle_steps_ = 0;
  std::string out_dir_, label_;
  fem::TimeFunction friction_;
  bool settled_ = false;
  double t_settled_ = 0, ke_settled_ = 0, ke_peak_ = 0, bin_ = 0;
  double work_in0_ = 0, balance0_ = 0, run_mu_ = 0;
  bool onset_ = false;  // the mass has started to move (centre of mass faster than 0.05 m/s)
  Vec2 com0_ = Vec2::Zero(), x_ref_ = Vec2::Zero();
  DepositProfile initial_;
};

}  // namespace fdem::cases
