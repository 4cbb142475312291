#pragma once
// The RVEs of an FE² run spread over MPI ranks (docs/theory.md §11): each rank holds and
// solves the RVEs of its share of the Gauss points (with its OpenMP threads), every rank
// runs the same macro Newton solver on the same data. What makes the bits independent of
// the ranks and threads:
//  - an RVE's solve depends only on its converged state and its increment, never on the
//    rank or thread that runs it (rve_material.hpp);
//  - after the updates of an iteration every rank receives every point's response and
//    trial state (exchange), so the assembly, the linear solve and every reduction run
//    on each rank in the same fixed (element, Gauss point) order as on one rank;
//  - an RVE moved to another rank is rebuilt from its snapshot the way a commit rebuilds
//    it (rve_message.hpp).
// The partition: contiguous runs of Gauss points, first of equal counts, then balanced by
// each RVE's wall time in the last step (the costs are shared, so every rank computes the
// same partition) whenever the busiest rank exceeds the mean by more than `tolerance`;
// the RVEs that change rank move between steps. Output and checkpoints are written by
// rank 0 with the serial HDF5 code, from RVEs gathered to it for the write.
#include <cstdint>
#include <span>
#include <vector>

#include "coupling/fe2/rve_material.hpp"
#include "fem/model.hpp"
#include "fem/point_exchange.hpp"

namespace fdem::fe2 {

class Fe2Distribution final : public fem::PointExchange {
 public:
  // Attaches to `material` (attached to `model`, every RVE present: a new run or a
  // restart) and keeps this rank's share of equal counts, releasing the other RVEs.
  Fe2Distribution(RveMaterial& material, const fem::FeModel& model, double tolerance = 0.1);
  ~Fe2Distribution() override;
  Fe2Distribution(const Fe2Distribution&) = delete;
  Fe2Distribution& operator=(const Fe2Distribution&) = delete;

  bool computes(int k) const override { return owner_[k] < 0 || owner_[k] == rank_; }
  void exchange(std::span<fem::MaterialResponse> responses, std::span<fem::MaterialState> trial,
                bool with_tangent) const override;

  // After a converged step, on every rank: every RVE's converged info and counters from
  // its rank, then the re-balance. Returns whether any rank was interrupted
  // (core::interrupted: the ranks stop together).
  bool after_step();
  // Rank 0 receives the converged RVEs of `slots` (nullptr: all) that other ranks hold,
  // as snapshots, and with_system also built (rve.h5 output); release_gathered() drops them.
  void gather_to_root(const std::vector<std::int64_t>* slots, bool with_system);
  void release_gathered();
  // Every rank learns the failed updates of the others (RveMaterial::failures lists all).
  void share_failures();
  // RveMaterial::settle: the points settled on each rank (`mine`, with their new stresses in
  // `states`) shared with every rank; returns all of them in slot order.
  std::vector<std::int64_t> share_settled(const std::vector<std::int64_t>& mine,
                                          std::span<fem::MaterialState> states);

  int owner(std::int64_t k) const { return owner_[k]; }
  // The last step's load: the busiest rank's RVE wall time over the mean (1: balanced);
  // RVEs moved between ranks so far.
  double imbalance() const { return imbalance_; }
  std::int64_t moved() const { return moved_; }
  // Bytes every rank received in the last exchange (all ranks' records; benchmark).
  std::int64_t last_exchange_bytes() const { return exchange_bytes_; }

 private:
  void assign(const std::vector<int>& owner);
  void rebalance();
  void release(std::int64_t k);

  RveMaterial& mat_;
  int rank_ = 0, size_ = 1;
  double tolerance_;
  std::vector<int> owner_;              // per Gauss point; -1: not an RVE (every rank updates it)
  std::vector<std::int64_t> rves_;      // the RVE slots, in order
  std::vector<std::int64_t> gathered_;  // held by rank 0 for an output only
  double imbalance_ = 1;
  std::int64_t moved_ = 0;
  mutable std::int64_t exchange_bytes_ = 0;
};

}  // namespace fdem::fe2
