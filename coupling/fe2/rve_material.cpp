#include "coupling/fe2/rve_material.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "coupling/fe2/fe2_distribution.hpp"
#include "coupling/fe2/rve_iterate_start.hpp"
#include "coupling/fe2/rve_symmetry.hpp"
#include "coupling/fe2/rve_tangent.hpp"

namespace fdem::fe2 {

namespace {
// The unit displacement gradient of strain component c (eps_xx, eps_yy, gamma_xy = 1): the
// directions of the perturbation tangent.
Mat2 unit_strain(int c) {
  Mat2 E = Mat2::Zero();
  if (c == 0)
    E(0, 0) = 1;
  else if (c == 1)
    E(1, 1) = 1;
  else
    E(0, 1) = E(1, 0) = 0.5;
  return E;
}

// Sum of a per-slot counter, in slot order.
std::int64_t total(const std::vector<std::int64_t>& per_slot) {
  std::int64_t n = 0;
  for (auto v : per_slot) n += v;
  return n;
}

// Coordination number 2 N_c / N over active contacts, from the per-pair forces.
double coordination(const dem::DemSystem& s) {
  const auto& pl = s.pairs();
  std::int64_t nc = 0;
  for (std::size_t k = 0; k < pl.size(); ++k) nc += (pl.fx[k] != 0.0 || pl.fy[k] != 0.0);
  return 2.0 * static_cast<double>(nc) / static_cast<double>(s.particles.size());
}
fem::Vec4 voigt4(const Mat2& s) { return {s(0, 0), s(1, 1), 0.5 * (s(0, 1) + s(1, 0)), 0.0}; }
// The small strain of a displacement-gradient increment with the engineering shear
// (xx, yy, gamma_xy): the convention of the tangents and of the shortcut's S.
Vec3 engineering_strain(const Mat2& dH) {
  const Vec3 e = fem::strain_increment(dH);
  return {e[0], e[1], 2 * e[2]};
}
}  // namespace

RveMaterial::RveMaterial(std::vector<RveSnapshot> packings, RveMaterialOptions options)
    : options_(options), store_(std::make_unique<Store>()) {
  if (packings.empty() || options_.rotation_angles < 0)
    throw RunError("RveMaterial: no packing, or negative angles");
  images_per_packing_ = options_.rotation_angles > 0  ? options_.rotation_angles
                        : options_.random_orientation ? kSquareSymmetries
                                                      : 1;
  if (packings.size() * images_per_packing_ > 65535)
    throw RunError("RveMaterial: more than 65535 images");
  const int n_images = static_cast<int>(packings.size()) * images_per_packing_;
  images_.resize(n_images);
  // Images are independent: in parallel (each with its own systems; the DEM loops inside
  // run serially in a parallel region), every image's result the same for any thread count.
  std::vector<std::string> errors(n_images);
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n_images; ++i) try {  // nothing may leave the parallel loop
      Image& im = images_[i];
      im.packing = i / images_per_packing_;
      im.index = i % images_per_packing_;
      const RveSnapshot& initial = packings[im.packing];
      if (options_.rotation_angles > 0) {
        im.angle = 2 * M_PI * (im.index + angle_offset(options_.orientation_seed, im.packing)) /
                   options_.rotation_angles;
        im.snap = rotated_image(initial, im.angle);
      } else {
        im.snap = im.index == 0 ? initial : symmetric_image(initial, square_symmetry(im.index));
      }
      // The initial state's stress, tangent and internal variables, from a built copy.
      dem::DemSystem s = build_rve(im.snap, options_.model);
      s.run(1);  // per-pair forces consistent with the history (the copy is discarded)
      im.stress = s.stress();
      im.info.tangent = network_tangent(s);
      im.info.coordination = coordination(s);
      RveScratch sc;
      im.info.unbalanced = unbalanced_ratio(s, sc);
      im.bonds = s.bonded_count();  // the same for every image of a packing
      if (options_.tangent == TangentKind::Perturbation || options_.shortcut_tolerance > 0) {
        // Perturbation tangent of the initial state (the base is the stress after one DEM
        // step from the snapshot, the state's stress of every Gauss point at t = 0): the
        // first tangent of a perturbation material, the S of the linear shortcut.
        dem::DemSystem w;
        Mat3 S;
        for (int c = 0; c < 3; ++c) {
          const Mat2 E = unit_strain(c);
          w = build_rve(im.snap, options_.model);
          auto rep = solve_increment(w, options_.perturbation * E, options_.solve, sc);
          const fem::Vec4 ds = (voigt4(rep.stress) - voigt4(im.stress)) / options_.perturbation;
          S.col(c) = ds.head<3>();
        }
        if (options_.tangent == TangentKind::Perturbation) im.info.tangent = S;
        im.S = S;
      }
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  for (int i = 0; i < n_images; ++i)
    if (!errors[i].empty())
      throw RunError("RVE initial state of packing " + std::to_string(i / images_per_packing_) +
                     ", image " + std::to_string(i % images_per_packing_) + ": " + errors[i]);
}

Mat3 RveMaterial::mean_initial_tangent() const {
  Mat3 D = Mat3::Zero();
  for (const auto& im : images_) D += im.info.tangent;
  return D / static_cast<double>(images_.size());
}

void RveMaterial::attach(const fem::FeModel& model, std::span<fem::MaterialState> states) {
  const std::int64_t np = model.n_points();
  owned_.assign(np, 0);
  auto& st = *store_;
  st.conv.assign(np, dem::DemSystem{});
  st.conv_snap.assign(np, RveSnapshot{});
  st.trial.assign(np, RveSnapshot{});
  st.conv_info.assign(np, RvePointInfo{});
  st.trial_info.assign(np, RvePointInfo{});
  st.solves.assign(np, 0);
  st.dem_steps.assign(np, 0);
  st.cost.assign(np, 0.0);
  st.trial_dH.assign(np, Mat2::Zero());
  st.trial_stress.assign(np, Mat2::Zero());
  st.trial_tangent.assign(np, Mat3::Zero());
  st.trial_valid.assign(np, 0);
  st.step_tangent.assign(np, 0);
  st.secant_dH.assign(np, Mat2::Zero());
  st.secant_stress.assign(np, Mat2::Zero());
  st.secant_D.assign(np, Mat3::Zero());
  st.secant_valid.assign(np, 0);
  st.linear.assign(np, 0);
  st.pending.assign(np, 0);
  st.linear_reach.assign(np, 0.0);
  st.shortcut_error.assign(np, 0.0);
  st.pending_dH.assign(np, Mat2::Zero());
  st.predictions.assign(np, 0);
  st.inexact.assign(np, 0);
  st.fresh.assign(np, 0);
  st.loose.assign(np, 0);
  st.warm_solves.assign(np, 0);
  st.continued_solves.assign(np, 0);
  point_image_.clear();
  if (images_.size() > 1) {
    point_image_.resize(np);
    const std::uint64_t seed = options_.orientation_seed;
    for (std::int64_t k = 0; k < np; ++k) {
      const int g = images_per_packing_ > 1 ? image_of_point(seed, k, images_per_packing_) : 0;
      const int p = n_packings() > 1 ? packing_of_point(seed, k, n_packings()) : 0;
      point_image_[k] = static_cast<std::uint16_t>(p * images_per_packing_ + g);
    }
  }
  for (int e = 0; e < model.n_elements(); ++e) {
    if (&model.material(e) != this) continue;
    for (int g = 0; g < model.ngp(e); ++g) {
      const std::int64_t k = static_cast<std::int64_t>(model.first_point(e)) + g;
      owned_[k] = 1;
      const Image& im = image(k);
      st.conv[k] = build_rve(im.snap, options_.model);
      st.conv_snap[k] = im.snap;
      st.trial[k] = im.snap;
      st.conv_info[k] = st.trial_info[k] = im.info;
      states[k].slot = k;
      states[k].stress = voigt4(im.stress);
    }
  }
  // One workspace per thread, each built by its own thread: its buffers come from that
  // thread's malloc arena, not interleaved with another thread's (the DEM step writes them
  // all the time; neighbouring buffers of two threads share cache lines at their ends).
  const int nt = omp_get_max_threads();
  st.work.resize(nt);
  st.scratch.assign(nt, RveScratch{});
#pragma omp parallel for schedule(static, 1) num_threads(nt)
  for (int t = 0; t < nt; ++t) st.work[t] = build_rve(images_[0].snap, options_.model);
}

void RveMaterial::restore(std::int64_t k, const RveSnapshot& snap, const RvePointInfo& info) {
  auto& st = *store_;
  st.conv[k] = build_rve(snap, options_.model);
  st.conv_snap[k] = snap;
  st.trial[k] = snap;
  st.conv_info[k] = st.trial_info[k] = info;
  st.new_step(k);
}

Mat2 RveMaterial::solve(dem::DemSystem& s, const Mat2& dH, RvePointInfo& info, RveScratch& sc,
                        std::int64_t broken_before, std::int64_t bonds,
                        const RveSolveOptions& o) const {
  const auto rep = solve_increment(s, dH, o, sc);
  info.ok = rep.ok;
  info.loose = rep.loose;
  info.failure.clear();
  if (!rep.ok) info.failure = "no equilibrium";
  info.unbalanced = rep.unbalanced;
  info.inertia = rep.inertia;
  info.steps = rep.deform_steps + rep.relax_steps;
  info.relax_steps = rep.relax_steps;
  info.coordination = coordination(s);
  info.broken_fraction =
      bonds > 0 ? static_cast<double>(broken_before + s.broken_bonds()) / static_cast<double>(bonds)
                : 0.0;
  info.tangent = network_tangent(s);
  return rep.stress;
}

fem::MaterialResponse RveMaterial::update(const Mat2& dH, const fem::MaterialState& converged,
                                          fem::MaterialState& trial, bool want_tangent) const {
  return respond(dH, converged, trial, want_tangent, store_->exact);
}

fem::MaterialResponse RveMaterial::respond(const Mat2& dH, const fem::MaterialState& converged,
                                           fem::MaterialState& trial, bool want_tangent,
                                           bool exact) const {
  fem::MaterialResponse r;
  const std::int64_t k = converged.slot;
  Store& st = *store_;
  trial = converged;
  if (!has(k)) {  // a state this material did not attach: a programming error, not input
    r.ok = false;
    return r;
  }
  const bool was_predicted = st.pending[k];
  st.pending[k] = 0;
  RvePointInfo& info = st.trial_info[k];
  if (dH.isZero(0.0)) {
    // The converged state is in equilibrium: the response is known without a solve.
    trial.regime = 0;
    st.inexact[k] = 0;
    r.stress = converged.stress.head<3>();
    r.tangent = st.conv_info[k].tangent;
    info = st.conv_info[k];
    return r;
  }
  // A wild Newton iterate (far beyond any load step) is refused without a DEM run: the
  // solver cuts the step.
  if (dH.cwiseAbs().maxCoeff() > options_.max_strain_increment) {
    info = st.conv_info[k];
    info.ok = false;
    info.failure = "strain increment " + std::to_string(dH.cwiseAbs().maxCoeff()) +
                   " above max_strain_increment";
    r.ok = false;
    return r;
  }
  if (!exact && st.linear[k] &&
      engineering_strain(dH).norm() <= options_.shortcut_reach * st.linear_reach[k])
    return predict(k, dH, converged, trial);
  // The Newton solver's second call of an iteration (same increment, now with the tangent):
  // the stress and the trial snapshot of the first call stand.
  // So is a confirmation (exact) call for a point solved at this increment already.
  // (An inexact solve, loose or warm, is not a confirmation.)
  const bool reuse = (want_tangent || exact) && st.trial_valid[k] && !(exact && st.inexact[k]) &&
                     (st.trial_dH[k].array() == dH.array()).all();
  Mat2 sig;
  if (reuse) {
    sig = st.trial_stress[k];
  } else if (!solve_point(k, dH, converged, was_predicted, exact, sig)) {
    r.ok = false;
    return r;
  }
  trial.stress = voigt4(sig);
  trial.strain.head<3>() += fem::strain_increment(dH);
  trial.regime = 1;
  r.stress = trial.stress.head<3>();
  r.ok = info.ok;
  if (!trial_tangent(k, dH, sig, converged, !reuse, want_tangent)) {
    r.ok = false;
    return r;
  }
  r.tangent = info.tangent;
  return r;
}

bool RveMaterial::trial_tangent(std::int64_t k, const Mat2& dH, const Mat2& sig,
                                const fem::MaterialState& converged, bool solved,
                                bool want_tangent) const {
  switch (options_.tangent) {
    case TangentKind::Network:
      return true;  // solve() left the network operator in the trial info
    case TangentKind::Secant:
      secant_tangent(k, dH, sig, converged, solved);
      return true;
    case TangentKind::Perturbation:
      return perturbation_tangent(k, dH, sig, want_tangent);
  }
  return true;
}

fem::MaterialResponse RveMaterial::predict(std::int64_t k, const Mat2& dH,
                                           const fem::MaterialState& converged,
                                           fem::MaterialState& trial) const {
  // Linear shortcut: the prediction (confirmed by an exact update before it is accepted).
  Store& st = *store_;
  trial.stress = converged.stress;
  trial.stress.head<3>() += image(k).S * engineering_strain(dH);
  trial.strain.head<3>() += fem::strain_increment(dH);
  trial.regime = 1;
  st.trial_info[k] = st.conv_info[k];
  st.trial_valid[k] = 0;
  st.pending[k] = 1;
  st.pending_dH[k] = dH;
  ++st.predictions[k];
  fem::MaterialResponse r;
  r.stress = trial.stress.head<3>();
  r.tangent = 0.5 * (image(k).S + image(k).S.transpose());
  return r;
}

bool RveMaterial::solve_point(std::int64_t k, const Mat2& dH, const fem::MaterialState& converged,
                              bool was_predicted, bool exact, Mat2& sig) const {
  Store& st = *store_;
  const int tid = omp_get_thread_num();
  dem::DemSystem& w = st.work[tid];
  RvePointInfo& info = st.trial_info[k];
  // Where this solve starts and at which tolerance (rve_iterate_start.hpp, eq. 6.8).
  const double loose_tol = options_.iterate_tolerance;
  const bool loose = !exact && loose_tol > options_.solve.tol_unbalanced;
  using WS = RveMaterialOptions::WarmStart;
  const bool keep_path = options_.warm_start == WS::Path;
  const LastIterate last{st.trial_valid[k] != 0, st.fresh[k] != 0, st.loose[k] != 0,
                         st.trial_dH[k]};
  const IterateStart start =
      iterate_start(last, dH, exact, options_.warm_start != WS::Off, keep_path);
  RveSolveOptions o = options_.solve;
  if (loose) o.tol_unbalanced = loose_tol;
  std::int64_t broken_before = st.conv_snap[k].broken_bonds;
  Mat2 d = dH;
  const double inertia_before = info.inertia;
  if (start == IterateStart::Converged) {
    w = st.conv[k];  // copy-assignment reuses the workspace's buffers
  } else {
    // The last iterate's state (its snapshot; the workspace may hold another point's RVE).
    broken_before = st.trial[k].broken_bonds;
    d = start == IterateStart::Continue ? Mat2::Zero() : increment_from(st.trial_dH[k], dH);
    if (start == IterateStart::Continue)
      o.max_relax_steps = std::max<std::int64_t>(1, o.max_relax_steps - info.relax_steps);
    w = build_rve(st.trial[k], options_.model);
  }
  st.trial_valid[k] = 0;
  const auto t0 = std::chrono::steady_clock::now();  // the point's cost (load balance only)
  try {  // nothing may leave the parallel loop: a DEM blow-up is a failed update
    sig = solve(w, d, info, st.scratch[tid], broken_before, image(k).bonds, o);
  } catch (const std::exception& e) {
    info.ok = false;
    info.failure = e.what();
    return false;
  }
  st.cost[k] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++st.solves[k];
  st.dem_steps[k] += info.steps;
  if (start == IterateStart::LastIterate) ++st.warm_solves[k];
  if (start == IterateStart::Continue) {
    ++st.continued_solves[k];
    info.inertia = inertia_before;  // the deformation was that of the continued solve
  }
  if (start != IterateStart::Continue) st.fresh[k] = start == IterateStart::Converged;
  st.loose[k] = loose;
  st.inexact[k] = loose || (start == IterateStart::LastIterate && !keep_path);
  take_snapshot(w, broken_before + w.broken_bonds(), st.trial[k]);
  st.trial_dH[k] = dH;
  st.trial_stress[k] = sig;
  st.trial_valid[k] = 1;
  if (options_.shortcut_tolerance > 0)
    check_linear(k, dH, sig, converged, was_predicted,
                 broken_before + w.broken_bonds() - st.conv_snap[k].broken_bonds);
  return true;
}

// Linear shortcut: was this solve linear (the shortcut's S, no bond broken since the
// converged state)? A confirmation of a prediction records how far the prediction was.
void RveMaterial::check_linear(std::int64_t k, const Mat2& dH, const Mat2& sig,
                               const fem::MaterialState& converged, bool was_predicted,
                               std::int64_t broken) const {
  Store& st = *store_;
  const Vec3 lin_eps = engineering_strain(dH);
  const Vec3 lin = converged.stress.head<3>() + image(k).S * lin_eps;
  const double err = (voigt4(sig).head<3>() - lin).norm();
  if (was_predicted)
    st.shortcut_error[k] = std::max(st.shortcut_error[k], err / std::max(lin.norm(), 1e-300));
  const double scale = converged.stress.head<3>().norm();
  st.linear[k] = st.trial_info[k].ok && broken == 0 && err <= options_.shortcut_tolerance * scale;
  st.linear_reach[k] = lin_eps.norm();
}

void RveMaterial::secant_tangent(std::int64_t k, const Mat2& dH, const Mat2& sig,
                                 const fem::MaterialState& converged, bool solved) const {
  Store& st = *store_;
  RvePointInfo& info = st.trial_info[k];
  if (solved) {
    // Broyden's update from the previous solve of this step (or from the converged
    // state), skipped when the strain change is too small to rise above the RVE's
    // response scatter (about 1e-4 of the stress for re-solves of nearly equal increments).
    const bool first = !st.secant_valid[k];
    Mat3 D = first ? info.tangent : st.secant_D[k];
    const Mat2 dH0 = first ? Mat2::Zero() : st.secant_dH[k];
    const fem::Vec4 s0 = first ? converged.stress : voigt4(st.secant_stress[k]);
    const Vec3 de = engineering_strain(dH - dH0);
    const Vec3 ds = (voigt4(sig) - s0).head<3>();
    const double ee = de.squaredNorm();
    // Safeguard: the measured stiffness along de must be positive and not above the
    // network operator's (an unloading stiffness bounds the response from above); a
    // change that breaks this is scatter or a contact event, not a tangent to learn.
    const double k_meas = de.dot(ds), k_net = de.dot(info.tangent * de);
    if (ee > 1e-6 * fem::strain_increment(dH).squaredNorm() && ee > 1e-18 && k_meas > 0 &&
        k_meas <= k_net)
      D += (ds - D * de) * de.transpose() / ee;
    st.secant_D[k] = D;
    st.secant_dH[k] = dH;
    st.secant_stress[k] = sig;
    st.secant_valid[k] = 1;
  }
  info.tangent = st.secant_D[k];
}

bool RveMaterial::perturbation_tangent(std::int64_t k, const Mat2& dH, const Mat2& sig,
                                       bool want_tangent) const {
  Store& st = *store_;
  RvePointInfo& info = st.trial_info[k];
  // The latest perturbation tangent (this step's, or the converged state's) stands unless
  // a new one is wanted: at every iteration, or once per load step.
  info.tangent = st.step_tangent[k] ? st.trial_tangent[k] : st.conv_info[k].tangent;
  const bool keep = !options_.tangent_every_iteration && st.step_tangent[k];
  if (!want_tangent || !info.ok || keep) return true;
  // Three more solves from the converged state, dH + h E_c (eps_xx, eps_yy, gamma_xy).
  const int tid = omp_get_thread_num();
  dem::DemSystem& w = st.work[tid];
  RvePointInfo pinfo;
  const auto t0 = std::chrono::steady_clock::now();
  for (int c = 0; c < 3; ++c) {
    const Mat2 E = unit_strain(c);
    w = st.conv[k];
    Mat2 sp;
    try {
      sp = solve(w, dH + options_.perturbation * E, pinfo, st.scratch[tid], 0, image(k).bonds);
    } catch (const std::exception& e) {
      info.ok = false;
      info.failure = std::string("perturbation solve: ") + e.what();
      return false;
    }
    ++st.solves[k];
    st.dem_steps[k] += pinfo.steps;
    info.tangent.col(c) = (voigt4(sp) - voigt4(sig)).head<3>() / options_.perturbation;
  }
  st.cost[k] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  st.trial_tangent[k] = info.tangent;
  st.step_tangent[k] = 1;
  return true;
}

void RveMaterial::commit(const fem::MaterialState& trial, fem::MaterialState& converged) const {
  const std::int64_t k = trial.slot;
  Store& st = *store_;
  if (has(k) && !local(k)) {  // another rank's RVE: it commits the RVE, this one the state
    converged = trial;
    st.pending[k] = 0;
    if (trial.regime == 1) converged.regime = 0;
    return;
  }
  if (has(k) && trial.regime == 1 && (st.pending[k] || st.inexact[k])) {
    // A predicted or inexact point committed without a confirmation (NewtonSolver confirms
    // before it accepts an iterate; another driver may not): its exact solve becomes the
    // state.
    fem::MaterialState solved;
    const Mat2& dH = st.pending[k] ? st.pending_dH[k] : st.trial_dH[k];
    if (!respond(dH, converged, solved, false, true).ok) {
      st.new_step(k);  // no real state to commit: the point keeps its converged one
      return;
    }
    converged = solved;
  } else {
    converged = trial;
  }
  if (!has(k) || trial.regime != 1) return;
  st.conv_snap[k] = st.trial[k];
  st.conv[k] = build_rve(st.conv_snap[k], options_.model);
  st.conv_info[k] = st.trial_info[k];
  st.new_step(k);
  converged.regime = 0;
}

std::vector<std::int64_t> RveMaterial::settle(std::span<fem::MaterialState> states,
                                              double threshold) {
  Store& st = *store_;
  const std::int64_t n = n_slots();
  std::vector<char> changed(n, 0);
  std::vector<RveSnapshot> snaps(n);
  std::vector<RvePointInfo> infos(n);
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t k = 0; k < n; ++k) {
    if (!local(k)) continue;
    const int tid = omp_get_thread_num();
    dem::DemSystem& w = st.work[tid];
    w = st.conv[k];
    Mat2 sig;
    try {
      w.run(options_.solve.min_deform_steps);  // its own motion, at the fixed cell
      sig = solve(w, Mat2::Zero(), infos[k], st.scratch[tid], st.conv_snap[k].broken_bonds,
                  image(k).bonds);
      st.dem_steps[k] += options_.solve.min_deform_steps + infos[k].steps;
    } catch (const std::exception&) {
      continue;  // a point that cannot even settle keeps its state (the run fails as before)
    }
    const fem::Vec4 s0 = states[k].stress;
    const Mat2 old{{s0[0], s0[2]}, {s0[2], s0[1]}};
    if (!infos[k].ok || (sig - old).norm() <= threshold * old.norm()) continue;
    take_snapshot(w, st.conv_snap[k].broken_bonds + w.broken_bonds(), snaps[k]);
    states[k].stress = voigt4(sig);
    changed[k] = 1;
  }
  std::vector<std::int64_t> out;
  for (std::int64_t k = 0; k < n; ++k)
    if (changed[k]) {
      restore(k, snaps[k], infos[k]);  // the settled state becomes the converged one
      ++st.solves[k];
      out.push_back(k);
    }
  // Over ranks: every rank learns of the others' settled points (their stresses, infos).
  if (distribution_) out = distribution_->share_settled(out, states);
  return out;
}

const fem::PointExchange* RveMaterial::exchange() const { return distribution_; }

bool RveMaterial::predicted() const {
  for (auto v : store_->pending)
    if (v) return true;
  for (auto v : store_->inexact)
    if (v) return true;
  return false;
}

void RveMaterial::begin_attempt() const {
  // The iterates of a cut attempt are no start for the solves of the next one.
  Store& st = *store_;
  if (options_.warm_start == RveMaterialOptions::WarmStart::Off &&
      !(options_.iterate_tolerance > 0))
    return;
  std::fill(st.fresh.begin(), st.fresh.end(), 0);
  std::fill(st.loose.begin(), st.loose.end(), 0);
  std::fill(st.inexact.begin(), st.inexact.end(), 0);
  std::fill(st.trial_valid.begin(), st.trial_valid.end(), 0);
}

std::int64_t RveMaterial::warm_solves() const { return total(store_->warm_solves); }

std::int64_t RveMaterial::continued_solves() const { return total(store_->continued_solves); }

std::int64_t RveMaterial::predictions() const { return total(store_->predictions); }

double RveMaterial::take_shortcut_error() {
  double e = 0;
  for (auto& v : store_->shortcut_error) {
    e = std::max(e, v);
    v = 0;
  }
  return e;
}

std::int64_t RveMaterial::dem_steps() const { return total(store_->dem_steps); }

std::vector<std::pair<std::int64_t, RvePointInfo>> RveMaterial::failures() const {
  std::vector<std::pair<std::int64_t, RvePointInfo>> out;
  for (std::int64_t k = 0; k < n_slots(); ++k)
    if (owned_[k] && !store_->trial_info[k].ok) out.emplace_back(k, store_->trial_info[k]);
  return out;
}

std::int64_t RveMaterial::solves() const { return total(store_->solves); }

}  // namespace fdem::fe2
