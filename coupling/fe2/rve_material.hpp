#pragma once
// The FE² material (docs/theory.md §6): a periodic DEM RVE at every Gauss point, behind the
// fem::Material interface so that the quasi-static Newton solver drives it like any other
// material. The heavy state lives in the material's own store, found through
// MaterialState::slot (the Gauss point's global index first_point(e) + g):
//   converged[k]  a prepared DemSystem in the last converged state (rebuilt from its
//                 snapshot at every commit, see rve_snapshot.hpp),
//   trial[k]      the snapshot the last update produced.
// update() copies converged[k] into the calling thread's workspace (no allocation once
// the workspace has grown), runs the strain-driven solve (rve_solve.hpp) with the whole
// increment dH of the step, and stores the trial snapshot: every Newton iteration starts
// again from the converged state, so rejected iterates never touch an RVE's history.
// update() is const and each call touches only slot k and its thread's workspace, so the
// FE loop runs Gauss points in parallel (a fem::CostlyMaterial: dynamic schedule).
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "coupling/fe2/rve_snapshot.hpp"
#include "coupling/fe2/rve_solve.hpp"
#include "fem/costly_material.hpp"
#include "fem/model.hpp"

namespace fdem::fe2 {

class Fe2Distribution;

// Network: the contact-network elastic operator (docs/theory.md §6). Perturbation: three more
// solves per Gauss point and iteration. Secant: the network operator of a step's first
// solve, corrected after every solve of the step by Broyden's rank-one secant update
//   D+ = D + (dsigma - D deps) deps^T / (deps . deps)
// with the change (deps, dsigma) from the previous solve of the step (the first one: from
// the converged state). No extra solve; it learns the RVE's softer response along the
// directions Newton actually moves in (the network operator is an unloading stiffness:
// past a peak it is tens of times too stiff there, and Newton then converges linearly at a
// rate near 1). Not symmetric.
enum class TangentKind { Network, Perturbation, Secant };

struct RveMaterialOptions {
  RveModel model;
  RveSolveOptions solve;
  TangentKind tangent = TangentKind::Network;
  double perturbation = 1e-5;  // strain of each perturbation solve
  // Perturbation tangent at every iteration (full Newton, the default) or once per load
  // step (at the first iteration that needs one, kept through the step's cuts until the
  // commit: a modified Newton at a quarter of the cost per iteration; it diverged past the
  // peak of cases/fe2_biaxial, where the tangent changes within a step).
  bool tangent_every_iteration = true;
  double density = 2000;               // macro density (kg/m^3; quasi-static: only reported)
  double max_strain_increment = 0.02;  // larger |dH_ij| in one solve: refused (wild iterate)
  // Linear shortcut (0: off). S is the relaxed elastic stiffness of the prepared RVE
  // (three perturbation solves, once: every point starts from it; the network operator is
  // the affine one, too stiff for a disordered packing). A point whose solve of the step
  // answered like S,
  //   |sigma - sigma_c - S eps| <= shortcut_tolerance |sigma_c|   and no bond broke,
  // gets the later iterates of the step predicted, sigma = sigma_c + S eps (tangent: S
  // symmetrized), as long as |eps| <= shortcut_reach |eps of that solve| (the range where
  // linearity was seen). The converged state is always a real solve: the Newton solver
  // confirms a converged iterate with exact updates (CostlyMaterial::set_exact) before accepting
  // it. Why: far from a band most RVEs of the hollow cylinder stay elastic, yet each was
  // re-solved at every Newton iteration the band points needed.
  double shortcut_tolerance = 0;
  double shortcut_reach = 1.5;
  // Each Gauss point's copy of the prepared RVE: as prepared (false), or one of its 8
  // symmetric images (rve_symmetry.hpp: the fabric turned by a multiple of 90 degrees,
  // or mirrored), drawn per point from orientation_seed (true). The images have the same
  // bonds, isotropic stress and isotropic moduli; they scatter the fabric orientation.
  // With several independently prepared packings (the constructor's list), each point
  // also gets one of them, drawn from the same seed (packing_of_point).
  bool random_orientation = false;
  std::uint64_t orientation_seed = 1;
  // Rotated images instead (> 0, random_orientation ignored): each packing is seen turned
  // by rotation_angles angles 2 pi (j + u_p) / rotation_angles, j = 0 .. rotation_angles-1
  // (u_p in [0, 1) drawn per packing, rve_symmetry.hpp angle_offset), one drawn per point;
  // the cell turns with the packing (rotated_image), so no direction of the macro problem
  // is special (the 8 images keep the cell's sides on the axes).
  int rotation_angles = 0;
  // Cheaper iterates (docs/theory.md §6, "Iterates and confirmations"; rve_iterate_start.hpp).
  // Only the converged state of a step must be a solve from the converged state of the
  // last step at solve.tol_unbalanced; the iterates before it only steer Newton. With
  // iterate_tolerance > 0 an iterate's solve stops at that (looser) unbalanced force ratio;
  // with warm_start an iterate's solve starts from the point's last iterate of the step
  // (increment (I + dH)(I + dH_last)^-1 - I) when it continues it (no unloading). Either
  // makes the point's update inexact: the Newton solver confirms a converged iterate with
  // exact updates (CostlyMaterial::set_exact), which continue the relaxation of an
  // iterate solved from the converged state at the same increment, or solve afresh.
  // Path: a warm iterate relaxed to solve.tol_unbalanced is exact (the state reached along
  // the step's iterates, which continue each other, is kept; no fresh confirmation).
  double iterate_tolerance = 0;  // 0: every solve at solve.tol_unbalanced
  enum class WarmStart { Off, Iterates, Path };
  WarmStart warm_start = WarmStart::Off;
};

// Per-Gauss-point internal variables (output, failure report).
struct RvePointInfo {
  Mat3 tangent = Mat3::Zero();
  double coordination = 0;       // 2 contacts / disks
  double broken_fraction = 0;    // broken bonds / bonds of the prepared RVE
  double unbalanced = 0;         // unbalanced force ratio at the end of the solve
  double inertia = 0;            // inertia number of the deformation phase
  std::int64_t steps = 0;        // DEM steps of the solve (deformation + relaxation)
  std::int64_t relax_steps = 0;  // of which relaxation (a continued solve's budget)
  bool ok = true;
  bool loose = false;   // accepted by solve.accept_unbalanced (above tol_unbalanced)
  std::string failure;  // why the last update failed (empty if ok)
};

class RveMaterial final : public fem::CostlyMaterial {
 public:
  // `packings`: the prepared RVEs (see rve_preparation.hpp): independently prepared
  // packings of the same material (Shahin et al., IJNME 2016), one drawn per Gauss point
  // (packing_of_point), each copied as prepared or as one of its symmetric images
  // or turned image (options.random_orientation, rotation_angles). Why several: one
  // packing's images share its bonds and strength, and its 8 symmetric images average to
  // a square-symmetric material; independent packings scatter fabric and strength as a
  // real sand's places differ. (The cell directions, which the 8 images keep on the axes,
  // are taken out by rotation_angles: with 8 packings and their 8 images the hollow
  // cylinder still failed near 45 degrees.)
  RveMaterial(std::vector<RveSnapshot> packings, RveMaterialOptions options);
  RveMaterial(RveSnapshot initial, RveMaterialOptions options)
      : RveMaterial(std::vector<RveSnapshot>{std::move(initial)}, options) {}

  std::string name() const override { return "rve"; }
  fem::MaterialResponse update(const Mat2& dH, const fem::MaterialState& converged,
                               fem::MaterialState& trial, bool want_tangent) const override;
  void commit(const fem::MaterialState& trial, fem::MaterialState& converged) const override;
  Mat3 elastic_tangent() const override { return initial_info().tangent; }
  bool symmetric_tangent() const override { return options_.tangent == TangentKind::Network; }
  bool tangent_on_demand() const override { return options_.tangent == TangentKind::Perturbation; }
  bool predicted() const override;
  void set_exact(bool on) const override { store_->exact = on; }
  // Over MPI ranks (fe2_distribution.hpp): the distribution that spreads the points.
  const fem::PointExchange* exchange() const override;
  void begin_attempt() const override;
  double density() const override { return options_.density; }
  double wave_modulus() const override { return initial_info().tangent(0, 0); }

  // Creates the RVEs of the Gauss points of the elements that use this material and sets
  // their initial states (slot, stress of the point's image of the prepared RVE). Sizes the
  // per-thread workspaces for omp_get_max_threads().
  void attach(const fem::FeModel& model, std::span<fem::MaterialState> states);
  // A converged RVE can be metastable: accepted when its unbalanced force ratio dipped
  // below the tolerance while its structure was about to give way (a buckling force chain
  // in a shear band), so that the next solve from it, however small the increment, ends
  // in another state (measured: -17 % of sigma_xx after 5,000 relaxation steps at an
  // increment of 1e-7). Newton then has no equilibrium near the last state. settle()
  // continues every converged RVE at its fixed cell (min_deform_steps of its own motion,
  // then the relaxation of a solve) and makes the result the converged state of the
  // points whose stress changed by more than `threshold` (relative, Frobenius) — they and
  // `states` (their stress) are updated, the others are left untouched. Returns the slots
  // that changed. Parallel over Gauss points like update().
  std::vector<std::int64_t> settle(std::span<fem::MaterialState> states, double threshold);
  // Restart: replaces the converged RVE of slot k and its internal variables.
  void restore(std::int64_t k, const RveSnapshot& snap, const RvePointInfo& info);

  const RveMaterialOptions& options() const { return options_; }
  // The first prepared RVE (as prepared: the image of identity).
  const RveSnapshot& initial() const { return images_[0].snap; }
  const RvePointInfo& initial_info() const { return images_[0].info; }
  Mat2 initial_stress() const { return images_[0].stress; }
  std::int64_t initial_bonds() const { return images_[0].bonds; }
  // Packing p as prepared, and the initial tangent averaged over every image of every
  // packing (the material's mean elastic operator: the Lamé comparison's moduli).
  int n_packings() const { return static_cast<int>(images_.size()) / images_per_packing_; }
  // (As prepared only without rotation_angles, else its first rotated image.)
  const RveSnapshot& packing(int p) const { return images_[p * images_per_packing_].snap; }
  Mat3 mean_initial_tangent() const;
  // The image of its packing slot k's RVE is (square_symmetry index, or angle index with
  // rotation_angles; 0 as prepared), the angle of the rotated image (radians, 0 without
  // rotation_angles), and its packing (0 unless several).
  int orientation(std::int64_t k) const { return image(k).index; }
  double rotation(std::int64_t k) const { return image(k).angle; }
  int packing_of(std::int64_t k) const { return image(k).packing; }
  bool has(std::int64_t k) const {
    return k >= 0 && k < static_cast<std::int64_t>(owned_.size()) && owned_[k];
  }
  // Slot k's RVE lives on this rank (always without a distribution over ranks).
  bool local(std::int64_t k) const { return has(k) && (local_.empty() || local_[k]); }
  const dem::DemSystem& converged(std::int64_t k) const { return store_->conv[k]; }
  const RvePointInfo& converged_info(std::int64_t k) const { return store_->conv_info[k]; }
  // Snapshot of the converged state of slot k (checkpoint, RVE output).
  RveSnapshot converged_snapshot(std::int64_t k) const { return store_->conv_snap[k]; }
  // Wall time of slot k's solves since the last re-balance over ranks (s; benchmark).
  double cost(std::int64_t k) const { return store_->cost[k]; }
  std::int64_t n_slots() const { return static_cast<std::int64_t>(owned_.size()); }
  // Gauss points whose last update failed (cleared at commit): slot and info.
  std::vector<std::pair<std::int64_t, RvePointInfo>> failures() const;
  // Totals since attach (benchmark): RVE solves and DEM steps.
  std::int64_t solves() const;
  std::int64_t dem_steps() const;
  // Linear shortcut: predicted updates since attach, and the largest deviation of a
  // confirming real solve from its prediction (relative to the stress) since the last call.
  std::int64_t predictions() const;
  // Cheaper iterates: solves started from a point's last iterate (warm_start), and
  // confirmations that continued an iterate's relaxation (iterate_tolerance), since attach.
  std::int64_t warm_solves() const;
  std::int64_t continued_solves() const;
  double take_shortcut_error();

  // The stand-alone solve of one RVE (what update() does for one Gauss point): from
  // `state` (a built RVE), increment dH; fills info and returns the stress.
  // The broken-bond fraction is relative to the first packing's bonds.
  Mat2 solve(dem::DemSystem& s, const Mat2& dH, RvePointInfo& info, RveScratch& sc,
             std::int64_t broken_before) const {
    return solve(s, dH, info, sc, broken_before, images_[0].bonds);
  }

 private:
  // solve() of a point whose packing has `bonds` bonds, with the solve options `o`.
  Mat2 solve(dem::DemSystem& s, const Mat2& dH, RvePointInfo& info, RveScratch& sc,
             std::int64_t broken_before, std::int64_t bonds, const RveSolveOptions& o) const;
  Mat2 solve(dem::DemSystem& s, const Mat2& dH, RvePointInfo& info, RveScratch& sc,
             std::int64_t broken_before, std::int64_t bonds) const {
    return solve(s, dH, info, sc, broken_before, bonds, options_.solve);
  }
  // update() with the exact flag explicit (commit of an unconfirmed prediction).
  fem::MaterialResponse respond(const Mat2& dH, const fem::MaterialState& converged,
                                fem::MaterialState& trial, bool want_tangent, bool exact) const;
  // The parts of respond() for slot k. predict: the linear shortcut's prediction.
  // solve_point: a real solve from the converged state (false: it failed; sig: its stress).
  // trial_tangent: the tangent of the trial info after the stress sig, one policy per
  // TangentKind (`solved`: sig comes from a solve of this call, not a reused one; false: a
  // perturbation solve failed): network as solve() left it, secant_tangent (Broyden
  // update), perturbation_tangent (three more solves when one is wanted).
  fem::MaterialResponse predict(std::int64_t k, const Mat2& dH, const fem::MaterialState& converged,
                                fem::MaterialState& trial) const;
  bool solve_point(std::int64_t k, const Mat2& dH, const fem::MaterialState& converged,
                   bool was_predicted, bool exact, Mat2& sig) const;
  void check_linear(std::int64_t k, const Mat2& dH, const Mat2& sig,
                    const fem::MaterialState& converged, bool was_predicted,
                    std::int64_t broken) const;
  bool trial_tangent(std::int64_t k, const Mat2& dH, const Mat2& sig,
                     const fem::MaterialState& converged, bool solved, bool want_tangent) const;
  void secant_tangent(std::int64_t k, const Mat2& dH, const Mat2& sig,
                      const fem::MaterialState& converged, bool solved) const;
  bool perturbation_tangent(std::int64_t k, const Mat2& dH, const Mat2& sig,
                            bool want_tangent) const;
  struct Store {
    std::vector<dem::DemSystem> conv;
    std::vector<RveSnapshot> conv_snap, trial;
    std::vector<RvePointInfo> conv_info, trial_info;
    // The last solve of each slot (its increment and stress), so that the Newton solver's
    // second call for the perturbation tangent (tangent_on_demand) does not redo it.
    std::vector<Mat2> trial_dH, trial_stress;
    std::vector<Mat3> trial_tangent;  // the step's perturbation tangent
    std::vector<char> trial_valid;
    std::vector<char> step_tangent;  // a perturbation tangent of this load step exists
    // Secant tangent: the last solve of the step (increment, stress, updated tangent).
    std::vector<Mat2> secant_dH, secant_stress;
    std::vector<Mat3> secant_D;
    std::vector<char> secant_valid;
    // A new converged state: the memories of the last step (reused solve, perturbation
    // and secant tangents) no longer apply.
    void new_step(std::int64_t k) {
      trial_valid[k] = step_tangent[k] = secant_valid[k] = linear[k] = pending[k] = 0;
      inexact[k] = fresh[k] = loose[k] = 0;
    }
    // Linear shortcut: linear[k] the step's solve was linear (up to strain norm
    // linear_reach[k]); pending[k] the last update was a prediction at pending_dH[k].
    std::vector<char> linear, pending;
    // Cheaper iterates: inexact[k] the last update is not an exact solve (a loose or warm
    // one); fresh[k] the last solve started from the converged state (its relaxation can
    // be continued to the tight tolerance).
    std::vector<char> inexact, fresh, loose;                  // loose[k]: at iterate_tolerance
    std::vector<std::int64_t> warm_solves, continued_solves;  // per slot
    std::vector<double> linear_reach, shortcut_error;
    std::vector<Mat2> pending_dH;
    std::vector<std::int64_t> predictions;
    bool exact = false;                   // no predictions (set_exact)
    std::vector<dem::DemSystem> work;     // one per thread
    std::vector<RveScratch> scratch;      // one per thread
    std::vector<std::int64_t> solves;     // per slot (summed in slot order)
    std::vector<std::int64_t> dem_steps;  // per slot: DEM steps of its solves
    std::vector<double> cost;             // per slot: wall time of its solves (s), balance
  };
  // One initial state per image of each prepared packing (one per packing without
  // random_orientation), packing-major: images_[p * images_per_packing_ + index].
  struct Image {
    int packing = 0, index = 0;
    double angle = 0;        // of a rotated image
    std::int64_t bonds = 0;  // of the packing (the same for all its images)
    RveSnapshot snap;
    Mat2 stress = Mat2::Zero();
    RvePointInfo info;
    Mat3 S = Mat3::Zero();  // of the linear shortcut (relaxed stiffness)
  };
  const Image& image(std::int64_t k) const {
    return images_[point_image_.empty() ? 0 : point_image_[k]];
  }
  RveMaterialOptions options_;
  int images_per_packing_ = 1;
  std::vector<Image> images_;
  std::vector<std::uint16_t> point_image_;  // per slot (attach), empty: all images_[0]
  std::vector<char> owned_;
  // Over MPI ranks (fe2_distribution.hpp): which slots this rank holds and solves (empty:
  // all), and the distribution, which moves RVEs and shares their results.
  friend class Fe2Distribution;
  std::vector<char> local_;
  Fe2Distribution* distribution_ = nullptr;
  std::unique_ptr<Store> store_;  // mutable through the pointer: update() is const
};

}  // namespace fdem::fe2
