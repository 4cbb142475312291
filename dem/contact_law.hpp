#pragma once
// The disk-disk (and disk-wall) contact law, docs/theory.md §2, Nguyen et al. 2021 eq. 3-5:
//   normal      f_n = k_n delta - c_n v_n                       (repulsive positive)
//   tangential  u_t += v_t dt,  f_t = -(k_t u_t + c_t v_t),  |f_t| <= mu |f_n|
//   cohesion    a bonded contact holds f_n >= -b_n and |f_t| <= b_t + mu max(f_n, 0);
//               exceeding either breaks the bond for good
//   contact     (contact_cohesion f_c > 0) every unbonded pair closer than the range
//   cohesion    f_c / k_n of the attraction holds f_n = k_n delta >= -f_c and
//               |f_t| <= mu (f_n + f_c): a cohesion that is lost when the pair is pulled
//               apart and found again when it touches (cemented or wet grains whose
//               cohesion re-forms; Gilabert, Roux & Castellanos, PRE 2007), unlike a bond;
//               with cohesion_reforms = false only the pairs marked cohesive carry it
//               (DemSystem::make_contacts_cohesive: the contacts of a prepared sample)
//               and a pair that lets go loses it for good: a bond that slides (a
//               dilating band loses it, the rest of the sample keeps it)
//   rolling     theta_r += (omega_j - omega_i) dt,  m_r = -k_r theta_r,  |m_r| <= mu_r r_eff |f_n|
// Forces act on j (minus on i); n points from i to j, t = (-n_y, n_x).
// The kernel is a small inline function on a kinematics struct (no virtual call per
// contact); the law's pieces are chosen by the fields of ContactParams.
#include <cmath>
#include <cstdint>

namespace fdem::dem {

enum class Damping : std::uint8_t {
  None,
  Restitution,       // c_n = 2 zeta sqrt(m_eff k_n), zeta from the restitution coefficient
  MassProportional,  // c_n = m_eff gamma_n, c_t = m_eff gamma_t (LAMMPS gran/hooke/history)
};

struct ContactParams {
  double kn = 0;  // normal stiffness (N/m per unit thickness)
  double kt = 0;  // tangential stiffness (N/m)
  double mu = 0;  // Coulomb friction coefficient
  Damping damping = Damping::None;
  double restitution = 1.0;  // with Damping::Restitution, in (0, 1]
  double gamma_n = 0.0;      // with Damping::MassProportional (1/s)
  double gamma_t = 0.0;      // with Damping::MassProportional (1/s)
  // Unbonded contacts carry no tension: f_n is clipped at 0 (off in the LAMMPS benchmark).
  bool no_tension = true;
  double kr = 0.0;    // rolling stiffness (N m / rad); 0 disables rolling resistance
  double mu_r = 0.0;  // rolling friction coefficient
  double bond_normal_strength = 0.0;  // b_n (N per unit thickness)
  double bond_shear_strength = 0.0;   // b_t (N per unit thickness)
  // f_c (N per unit thickness; 0: off). The energy bookkeeping does not count the
  // attraction's well (f_c^2 / 2 k_n per pair): runs that check the energy leave it off.
  double contact_cohesion = 0.0;
  // true: every pair within reach carries f_c (re-formed on touching); false: only the
  // pairs marked cohesive, until they let go.
  bool cohesion_reforms = true;

  // zeta = -ln e / sqrt(pi^2 + ln^2 e)
  double damping_ratio() const {
    if (damping != Damping::Restitution || restitution >= 1.0) return 0.0;
    const double l = std::log(restitution);
    return -l / std::sqrt(3.14159265358979323846 * 3.14159265358979323846 + l * l);
  }
};

// History of one contact (kept across neighbour rebuilds, keyed by the particle pair).
struct ContactState {
  double ut = 0.0;       // elastic tangential displacement along t (m)
  double theta_r = 0.0;  // elastic relative rotation (rad)
  std::uint8_t bonded = 0;
  std::uint8_t cohesive = 0;  // carries the contact cohesion (with cohesion_reforms = false)
};

struct ContactKinematics {
  double delta;  // overlap r_i + r_j - d (negative: gap)
  double vn;     // (v_j - v_i) . n, separation rate
  double vt;     // sliding velocity of j relative to i along t
  double wrel;   // omega_j - omega_i
  double m_eff;
  double r_eff;
  // Energy bookkeeping only: the relative velocities predicted at the full step,
  // v_{n+1} ~ v_{n+1/2} + dt/2 a_n. A force evaluated with v_{n+1/2} acts over the interval
  // [n+1/2, n+3/2] of velocity Verlet, so its power is F . v_{n+1}; using v_{n+1/2} instead
  // makes an O(dt) error in the dissipation integrals, this an O(dt^2) one.
  double vn_full = 0, vt_full = 0, wrel_full = 0;
};

struct ContactForce {
  double fn = 0, ft = 0, mr = 0;  // on j, along n and t; rolling moment on j
  // energy dissipated during this step (J per unit thickness), filled when asked for
  double d_friction = 0, d_viscous = 0, d_rolling = 0, d_bond = 0;
  bool broke = false;
};

// Precomputed per-law constants, so the kernel does no log/sqrt of parameters.
struct ContactLaw {
  ContactParams p;
  double zeta2 = 0;  // 2 zeta, for c_n = 2 zeta sqrt(m_eff k_n)
  explicit ContactLaw(const ContactParams& params = {})
      : p(params), zeta2(2 * params.damping_ratio()) {}

  // Cohesion = false / Rolling = false: the caller knows p.contact_cohesion = 0 / p.kr = 0,
  // so those branches are left out of the code (the same operations, the same bits).
  template <bool Energy, bool Cohesion = true, bool Rolling = true>
  inline ContactForce force(const ContactKinematics& k, ContactState& s, double dt) const {
    ContactForce out;
    // Open contact (beyond the attraction's range): history (and a cohesion that does not
    // re-form) is forgotten.
    const double fc_open = Cohesion ? cohesion_of(s) : 0.0;
    if (!s.bonded && (fc_open > 0.0 ? p.kn * k.delta < -fc_open : k.delta <= 0.0)) {
      if constexpr (Energy) forget_energy(s, out);
      s.ut = 0.0;
      s.theta_r = 0.0;
      s.cohesive = 0;
      return out;
    }
    const double ut_old = s.ut, th_old = s.theta_r;
    double cn = 0.0, ct = 0.0;
    if (p.damping == Damping::Restitution) {
      cn = zeta2 * std::sqrt(k.m_eff * p.kn);
    } else if (p.damping == Damping::MassProportional) {
      cn = k.m_eff * p.gamma_n;
      ct = k.m_eff * p.gamma_t;
    }
    const double fn_el = p.kn * k.delta;
    double fn = fn_el - cn * k.vn;
    const double ut_trial = s.ut + k.vt * dt;
    double ft = -(p.kt * ut_trial + ct * k.vt);
    bool capped_by_friction = true;
    if (s.bonded) {
      const double shear_limit = p.bond_shear_strength + p.mu * std::fmax(fn, 0.0);
      if (fn_el < -p.bond_normal_strength || std::fabs(ft) > shear_limit) {
        s.bonded = 0;
        out.broke = true;
        if (k.delta <= 0.0) {  // broken in tension: the stored spring energy is released
          if constexpr (Energy)
            out.d_bond = 0.5 * p.kn * k.delta * k.delta + 0.5 * p.kt * s.ut * s.ut +
                         (p.kr > 0 ? 0.5 * p.kr * s.theta_r * s.theta_r : 0.0);
          s.ut = 0.0;
          s.theta_r = 0.0;
          return out;
        }
      } else {
        capped_by_friction = false;
      }
    }
    const double fc = s.bonded ? 0.0 : fc_open;  // (a bond broken in shear just now: unbonded)
    if (!s.bonded && p.no_tension && fn < -fc) fn = -fc;
    s.ut = ut_trial;
    bool slipped = false;
    if (capped_by_friction) {
      // Coulomb, shifted by the contact cohesion (fn >= -f_c there).
      const double limit = fc > 0.0 ? p.mu * (fn + fc) : p.mu * std::fabs(fn);
      if (std::fabs(ft) > limit) {  // Coulomb slip: scale back, reset u_t consistently
        const double ft_new = std::copysign(limit, ft);
        slipped = true;
        s.ut = p.kt > 0 ? -(ft_new + ct * k.vt) / p.kt : 0.0;
        ft = ft_new;
        // Work done on the contact by the sliding minus what its spring stored (this also
        // counts the spring energy lost when a falling f_n lowers the cap).
        if constexpr (Energy)
          out.d_friction = -ft * k.vt_full * dt - 0.5 * p.kt * (s.ut * s.ut - ut_old * ut_old);
      }
    }
    if constexpr (Energy) {
      // Power of the viscous force actually applied: when the no-tension clip cuts the
      // damping short, only fn - fn_el of it acts (and the spring energy is lost with it).
      out.d_viscous = -(fn - fn_el) * k.vn_full * dt;
      if (!slipped) out.d_viscous += ct * k.vt * k.vt_full * dt;  // (slip counts it already)
    }
    if (Rolling && p.kr > 0.0) {
      const double th_trial = s.theta_r + k.wrel * dt;
      double mr = -p.kr * th_trial;
      const double limit = p.mu_r * k.r_eff * std::fabs(fn);
      s.theta_r = th_trial;
      if (std::fabs(mr) > limit) {
        mr = std::copysign(limit, mr);
        s.theta_r = -mr / p.kr;
        if constexpr (Energy)
          out.d_rolling =
              -mr * k.wrel_full * dt - 0.5 * p.kr * (s.theta_r * s.theta_r - th_old * th_old);
      }
      out.mr = mr;
    }
    out.fn = fn;
    out.ft = ft;
    return out;
  }

  // The contact cohesion an unbonded pair carries: f_c, or (cohesion_reforms = false) f_c
  // only while the pair is marked cohesive.
  double cohesion_of(const ContactState& s) const {
    return p.cohesion_reforms || s.cohesive ? p.contact_cohesion : 0.0;
  }

  // A contact that opens forgets its springs: their energy is dissipated.
  void forget_energy(const ContactState& s, ContactForce& out) const {
    out.d_friction += 0.5 * p.kt * s.ut * s.ut;
    if (p.kr > 0.0) out.d_rolling += 0.5 * p.kr * s.theta_r * s.theta_r;
  }

  // Elastic energy stored in a contact (J per unit thickness).
  double elastic_energy(double delta, const ContactState& s) const {
    double e = 0.0;
    if (s.bonded || delta > 0.0) e += 0.5 * p.kn * delta * delta;
    e += 0.5 * p.kt * s.ut * s.ut;
    if (p.kr > 0.0) e += 0.5 * p.kr * s.theta_r * s.theta_r;
    return e;
  }
};

}  // namespace fdem::dem
