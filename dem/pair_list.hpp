#pragma once
// Verlet half list of particle pairs (i < j) in CSR form, with the history of each pair
// and the result of the last force evaluation (DESIGN.md §2, "contact array + CSR").
// Each contact's force is computed once into the pair arrays (contacts are independent,
// so any thread may do it); each particle then sums its own pairs in a fixed order:
// first those where it is i (contiguous), then those where it is j (reverse index list).
// The sum order never depends on the thread count, so results are bit-identical.
#include <cstdint>
#include <vector>

#include "dem/contact_law.hpp"

namespace fdem::dem {

struct PairList {
  std::vector<std::int32_t> start;  // size N+1: pairs of i are [start[i], start[i+1])
  std::vector<std::int32_t> j;      // partner of each pair (j > i)
  std::vector<std::int8_t> sx, sy;  // periodic image of j: x_j + h (sx, sy)
  std::vector<ContactState> state;  // history, carried across rebuilds
  std::vector<double> fx, fy;       // force on j from i (last evaluation)
  std::vector<double> ti, tj;       // torques on i and j
  std::vector<std::int32_t> rstart; // size N+1: pairs where particle is j
  std::vector<std::int32_t> rpair;

  std::size_t size() const { return j.size(); }
  // Index of pair (a, b), a < b, or -1.
  std::int32_t find(std::int32_t a, std::int32_t b) const;
  void build_reverse(std::size_t n_particles);
  void resize_results() {
    fx.assign(j.size(), 0.0);
    fy.assign(j.size(), 0.0);
    ti.assign(j.size(), 0.0);
    tj.assign(j.size(), 0.0);
  }
};

}  // namespace fdem::dem
