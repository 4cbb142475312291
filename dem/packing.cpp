#include "dem/packing.hpp"

#include <algorithm>
#include <random>

#include "core/error.hpp"
#include "core/h5_file.hpp"

namespace fdem::dem {

double generate_lattice(Particles& p, const LatticeSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double s = spec.spacing > 0 ? spec.spacing : 2 * spec.radius_max * (1 + spec.gap);
  std::int64_t next_id = p.id.empty() ? 1 : *std::max_element(p.id.begin(), p.id.end()) + 1;
  for (int iy = 0; iy < spec.ny; ++iy)
    for (int ix = 0; ix < spec.nx; ++ix) {
      const double d = 2 * spec.radius_min + u(rng) * 2 * (spec.radius_max - spec.radius_min);
      const double r = 0.5 * d;
      const double free = 0.5 * s - r;  // room to move without touching a neighbour site
      const double jx = spec.jitter * free * (2 * u(rng) - 1);
      const double jy = spec.jitter * free * (2 * u(rng) - 1);
      const Vec2 c = spec.origin + Vec2((ix + 0.5) * s + jx, (iy + 0.5) * s + jy);
      p.add(next_id++, c, r, disk_mass(spec.density, r));
    }
  return s;
}

std::vector<PairHistoryRecord> pair_history(const DemSystem& s) {
  std::vector<PairHistoryRecord> out;
  const auto& pl = s.pairs();
  const auto& id = s.particles.id;
  for (std::size_t i = 0; i + 1 < pl.start.size(); ++i)
    for (std::int32_t q = pl.start[i]; q < pl.start[i + 1]; ++q) {
      const auto& st = pl.state[q];
      if (st.ut == 0.0 && st.theta_r == 0.0 && !st.bonded && !st.cohesive) continue;
      out.push_back({id[i], id[pl.j[q]], st});
    }
  return out;
}

std::size_t restore_pair_history(DemSystem& s, const std::vector<PairHistoryRecord>& h) {
  // Map user id -> index, then write each record onto its pair (rebuilding first so that
  // bonded pairs further apart than the cutoff get into the list).
  auto index_of = [&]() {
    std::vector<std::pair<std::int64_t, std::int32_t>> m;
    for (std::size_t i = 0; i < s.particles.size(); ++i) m.emplace_back(s.particles.id[i], static_cast<std::int32_t>(i));
    std::sort(m.begin(), m.end());
    return m;
  };
  auto find = [](const std::vector<std::pair<std::int64_t, std::int32_t>>& m, std::int64_t id) {
    auto it = std::lower_bound(m.begin(), m.end(), std::make_pair(id, std::int32_t{-1}));
    return (it != m.end() && it->first == id) ? it->second : -1;
  };
  const auto m = index_of();
  std::size_t restored = 0;
  PairList& pl = s.mutable_pairs();
  for (const auto& r : h) {
    const auto a = find(m, r.id_i), b = find(m, r.id_j);
    if (a < 0 || b < 0) throw InputError("packing history names a particle id that does not exist");
    const auto q = pl.find(std::min(a, b), std::max(a, b));
    if (q < 0) continue;
    ContactState st = r.state;
    if (a > b) st.theta_r = -st.theta_r;
    pl.state[q] = st;
    ++restored;
  }
  return restored;
}

void save_packing(const DemSystem& s, const std::string& path) {
  core::H5File f(path, core::H5File::Mode::Create);
  const auto& p = s.particles;
  const std::size_t n = p.size();
  std::vector<double> pos(2 * n), vel(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    pos[2 * i] = p.x[i];
    pos[2 * i + 1] = p.y[i];
    vel[2 * i] = p.vx[i];
    vel[2 * i + 1] = p.vy[i];
  }
  f.write("/packing/id", p.id, {n});
  f.write("/packing/position", pos, {n, 2});
  f.write("/packing/velocity", vel, {n, 2});
  f.write("/packing/radius", p.r, {n});
  f.write("/packing/mass", p.m, {n});
  f.write("/packing/spin", p.omega, {n});
  f.write("/packing/theta", p.theta, {n});
  const std::vector<double> h{s.cell.h(0, 0), s.cell.h(0, 1), s.cell.h(1, 0), s.cell.h(1, 1)};
  f.write("/packing/cell", h, {2, 2});
  const char* kinds[] = {"open", "periodic_x", "periodic"};
  f.attribute("/packing", "boundary", std::string(kinds[static_cast<int>(s.boundary)]));
  const auto hist = pair_history(s);
  std::vector<std::int64_t> ids;
  std::vector<double> ut, th;
  std::vector<std::uint8_t> bonded, cohesive;
  for (const auto& r : hist) {
    ids.push_back(r.id_i);
    ids.push_back(r.id_j);
    ut.push_back(r.state.ut);
    th.push_back(r.state.theta_r);
    bonded.push_back(r.state.bonded);
    cohesive.push_back(r.state.cohesive);
  }
  f.write("/packing/history/ids", ids, {hist.size(), 2});
  f.write("/packing/history/ut", ut, {hist.size()});
  f.write("/packing/history/theta_r", th, {hist.size()});
  f.write("/packing/history/bonded", bonded, {hist.size()});
  f.write("/packing/history/cohesive", cohesive, {hist.size()});
}

LoadedPacking load_packing(const std::string& path) {
  core::H5File f(path, core::H5File::Mode::Read);
  if (!f.exists("/packing/position"))
    throw InputError(path + ": not an fdem packing (no /packing/position)");
  LoadedPacking out;
  std::vector<std::uint64_t> dims;
  const auto pos = f.read_doubles("/packing/position", &dims);
  const std::size_t n = dims.at(0);
  const auto vel = f.read_doubles("/packing/velocity");
  const auto r = f.read_doubles("/packing/radius");
  const auto m = f.read_doubles("/packing/mass");
  const auto w = f.read_doubles("/packing/spin");
  const auto th = f.read_doubles("/packing/theta");
  const auto id = f.read_ints("/packing/id");
  if (vel.size() != 2 * n || r.size() != n || m.size() != n || id.size() != n)
    throw InputError(path + ": /packing datasets have inconsistent sizes");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(r[i] > 0) || !(m[i] > 0))
      throw InputError(path + ": /packing/radius or mass of particle " + std::to_string(id[i]) + " is not > 0");
    out.particles.add(id[i], Vec2(pos[2 * i], pos[2 * i + 1]), r[i], m[i], Vec2(vel[2 * i], vel[2 * i + 1]), w[i]);
    out.particles.theta[i] = th[i];
  }
  const auto h = f.read_doubles("/packing/cell");
  out.cell << h[0], h[1], h[2], h[3];
  const auto kind = f.read_string_attribute("/packing", "boundary");
  out.boundary = kind == "periodic" ? Boundary::Periodic
                 : kind == "periodic_x" ? Boundary::PeriodicX : Boundary::Open;
  const auto ids = f.read_ints("/packing/history/ids");
  const auto ut = f.read_doubles("/packing/history/ut");
  const auto thr = f.read_doubles("/packing/history/theta_r");
  const auto bonded = f.read_ints("/packing/history/bonded");
  // (packings written before the flag existed: no pair marked cohesive)
  const auto cohesive = f.exists("/packing/history/cohesive") ? f.read_ints("/packing/history/cohesive")
                                                              : std::vector<std::int64_t>(ut.size(), 0);
  if (cohesive.size() != ut.size()) throw InputError(path + ": /packing/history datasets have inconsistent sizes");
  for (std::size_t k = 0; k < ut.size(); ++k) {
    ContactState st;
    st.ut = ut[k];
    st.theta_r = thr[k];
    st.bonded = static_cast<std::uint8_t>(bonded[k]);
    st.cohesive = static_cast<std::uint8_t>(cohesive[k]);
    out.history.push_back({ids[2 * k], ids[2 * k + 1], st});
  }
  return out;
}

}  // namespace fdem::dem
