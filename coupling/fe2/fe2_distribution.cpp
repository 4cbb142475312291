#include "coupling/fe2/fe2_distribution.hpp"

#include <algorithm>

#include "core/interrupt.hpp"
#include "core/mpi_context.hpp"
#include "coupling/fe2/rve_message.hpp"

namespace fdem::fe2 {
namespace {

template <class M>
void put_matrix(core::ByteWriter& w, const M& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) w.put(m.data()[i]);
}
template <class M>
void get_matrix(core::ByteReader& r, M& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = r.get<double>();
}

void put_state(core::ByteWriter& w, const fem::MaterialState& s) {
  put_matrix(w, s.stress);
  put_matrix(w, s.strain);
  put_matrix(w, s.plastic_strain);
  w.put(s.eq_plastic_strain);
  w.put(s.slot);
  w.put(s.regime);
}
void get_state(core::ByteReader& r, fem::MaterialState& s) {
  get_matrix(r, s.stress);
  get_matrix(r, s.strain);
  get_matrix(r, s.plastic_strain);
  s.eq_plastic_strain = r.get<double>();
  s.slot = r.get<std::int64_t>();
  s.regime = r.get<int>();
}

// Each rank's records, all ranks' in rank order: fn(k, reader) for every record.
template <class F>
void for_each_record(const std::vector<char>& all, F&& fn) {
  core::ByteReader r(all);
  while (!r.done()) fn(r.get<std::int64_t>(), r);
}

}  // namespace

Fe2Distribution::Fe2Distribution(RveMaterial& material, const fem::FeModel& model, double tolerance)
    : mat_(material), rank_(core::mpi::rank()), size_(core::mpi::size()), tolerance_(tolerance) {
  const std::int64_t np = model.n_points();
  owner_.assign(np, -1);
  for (std::int64_t k = 0; k < np; ++k)
    if (mat_.has(k)) rves_.push_back(k);
  // Equal counts in slot order: no cost is known before the first step.
  std::vector<int> owner(np, -1);
  const auto n = static_cast<std::int64_t>(rves_.size());
  for (std::int64_t i = 0; i < n; ++i) owner[rves_[i]] = static_cast<int>(i * size_ / n);
  mat_.local_.assign(np, 0);
  assign(owner);
  mat_.distribution_ = this;
}

Fe2Distribution::~Fe2Distribution() {
  mat_.distribution_ = nullptr;
  mat_.local_.clear();
}

void Fe2Distribution::release(std::int64_t k) {
  auto& st = *mat_.store_;
  st.conv[k] = dem::DemSystem{};
  st.conv_snap[k] = RveSnapshot{};
  st.trial[k] = RveSnapshot{};
}

// The new owners: an RVE that changes rank moves as its converged snapshot (the infos and
// counters are on every rank already); the new rank rebuilds it as a commit would.
void Fe2Distribution::assign(const std::vector<int>& owner) {
  auto& st = *mat_.store_;
  core::ByteWriter w;
  for (auto k : rves_)
    if (owner_[k] == rank_ && owner[k] != rank_) {
      w.put(k);
      put_snapshot(w, st.conv_snap[k]);
    }
  const bool first = std::all_of(rves_.begin(), rves_.end(), [&](auto k) { return owner_[k] < 0; });
  if (!first) {
    const auto all = core::mpi::allgather(w.bytes);
    for_each_record(all, [&](std::int64_t k, core::ByteReader& r) {
      RveSnapshot s = get_snapshot(r);
      if (owner[k] == rank_) mat_.restore(k, s, st.conv_info[k]);
      ++moved_;
    });
  }
  for (auto k : rves_) {
    mat_.local_[k] = owner[k] == rank_;
    if (!mat_.local_[k] && (first || owner_[k] == rank_)) release(k);
  }
  owner_ = owner;
}

void Fe2Distribution::exchange(std::span<fem::MaterialResponse> responses,
                               std::span<fem::MaterialState> trial, bool with_tangent) const {
  const auto& st = *mat_.store_;
  core::ByteWriter w;
  for (auto k : rves_) {
    if (owner_[k] != rank_) continue;
    w.put(k);
    put_matrix(w, responses[k].stress);
    if (with_tangent) put_matrix(w, responses[k].tangent);
    w.put(static_cast<char>(responses[k].ok));
    put_state(w, trial[k]);
    w.put(st.pending[k]);
  }
  const auto all = core::mpi::allgather(w.bytes);
  exchange_bytes_ = static_cast<std::int64_t>(all.size());
  auto& pending = mat_.store_->pending;
  for_each_record(all, [&](std::int64_t k, core::ByteReader& r) {
    fem::MaterialResponse& resp = responses[k];
    get_matrix(r, resp.stress);
    if (with_tangent) get_matrix(r, resp.tangent);
    resp.ok = r.get<char>() != 0;
    get_state(r, trial[k]);
    pending[k] = r.get<char>();  // predicted(): any rank's prediction
  });
}

bool Fe2Distribution::after_step() {
  auto& st = *mat_.store_;
  core::ByteWriter w;
  for (auto k : rves_) {
    if (owner_[k] != rank_) continue;
    w.put(k);
    put_info(w, st.conv_info[k]);
    w.put(st.solves[k]);
    w.put(st.dem_steps[k]);
    w.put(st.predictions[k]);
    w.put(st.shortcut_error[k]);
    w.put(st.cost[k]);
  }
  const auto all = core::mpi::allgather(w.bytes);
  for_each_record(all, [&](std::int64_t k, core::ByteReader& r) {
    const RvePointInfo in = get_info(r);
    const auto solves = r.get<std::int64_t>(), steps = r.get<std::int64_t>(),
               predictions = r.get<std::int64_t>();
    const double err = r.get<double>(), cost = r.get<double>();
    if (owner_[k] == rank_) return;
    st.conv_info[k] = in;
    st.solves[k] = solves;
    st.dem_steps[k] = steps;
    st.predictions[k] = predictions;
    st.shortcut_error[k] = err;
    st.cost[k] = cost;
  });
  rebalance();
  return core::mpi::any(core::interrupted());
}

// Contiguous runs of Gauss points of equal cost (each point to the rank its cost's midpoint
// falls in), when the busiest rank's cost is above (1 + tolerance) times the mean. Every rank
// has the same costs (after_step), so every rank computes the same partition.
void Fe2Distribution::rebalance() {
  auto& cost = mat_.store_->cost;
  std::vector<double> load(size_, 0.0);
  double total = 0;
  for (auto k : rves_) {
    load[owner_[k]] += cost[k];
    total += cost[k];
  }
  const double mean = total / size_;
  imbalance_ = mean > 0 ? *std::max_element(load.begin(), load.end()) / mean : 1.0;
  if (mean > 0 && imbalance_ > 1 + tolerance_) {
    std::vector<int> owner(owner_);
    double before = 0;
    for (auto k : rves_) {
      const double mid = (before + 0.5 * cost[k]) / mean;
      owner[k] = std::min(size_ - 1, static_cast<int>(mid));
      before += cost[k];
    }
    assign(owner);
  }
  for (auto k : rves_) cost[k] = 0;
}

void Fe2Distribution::gather_to_root(const std::vector<std::int64_t>* slots, bool with_system) {
  auto& st = *mat_.store_;
  core::ByteWriter w;
  const auto& list = slots ? *slots : rves_;
  if (rank_ != 0)
    for (auto k : list)
      if (mat_.has(k) && owner_[k] == rank_) {
        w.put(k);
        put_snapshot(w, st.conv_snap[k]);
      }
  const auto all = core::mpi::gather_to_root(w.bytes);
  if (rank_ != 0) return;
  for_each_record(all, [&](std::int64_t k, core::ByteReader& r) {
    st.conv_snap[k] = get_snapshot(r);
    if (with_system) st.conv[k] = build_rve(st.conv_snap[k], mat_.options_.model);
    gathered_.push_back(k);
  });
}

void Fe2Distribution::release_gathered() {
  for (auto k : gathered_) release(k);
  gathered_.clear();
}

void Fe2Distribution::share_failures() {
  auto& st = *mat_.store_;
  core::ByteWriter w;
  for (auto k : rves_)
    if (owner_[k] == rank_ && !st.trial_info[k].ok) {
      w.put(k);
      put_failure(w, st.trial_info[k]);
    }
  const auto all = core::mpi::allgather(w.bytes);
  for_each_record(all, [&](std::int64_t k, core::ByteReader& r) {
    RvePointInfo in = get_failure(r);
    if (owner_[k] != rank_) st.trial_info[k] = std::move(in);
  });
}

std::vector<std::int64_t> Fe2Distribution::share_settled(const std::vector<std::int64_t>& mine,
                                                         std::span<fem::MaterialState> states) {
  auto& st = *mat_.store_;
  core::ByteWriter w;
  for (auto k : mine) {
    w.put(k);
    put_matrix(w, states[k].stress);
    put_info(w, st.conv_info[k]);
    w.put(st.solves[k]);
    w.put(st.dem_steps[k]);
  }
  const auto all = core::mpi::allgather(w.bytes);
  std::vector<std::int64_t> out;
  for_each_record(all, [&](std::int64_t k, core::ByteReader& r) {
    fem::Vec4 s;
    get_matrix(r, s);
    const RvePointInfo in = get_info(r);
    const auto solves = r.get<std::int64_t>(), steps = r.get<std::int64_t>();
    out.push_back(k);
    if (owner_[k] == rank_) return;
    states[k].stress = s;
    st.conv_info[k] = in;
    st.solves[k] = solves;
    st.dem_steps[k] = steps;
  });
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace fdem::fe2
