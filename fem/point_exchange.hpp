#pragma once
// Costly material updates spread over processes (the FE² RVEs over MPI ranks, docs/theory.md
// §11): each process computes the updates of the points it owns, then exchange() fills in
// every other point's response and trial state, so that every process holds all of them
// and goes on (assembly, Newton solve) with the same data. Each point's values are written
// into its own slot: the result does not depend on who computed it.
#include <span>

#include "fem/material.hpp"

namespace fdem::fem {

class PointExchange {
 public:
  virtual ~PointExchange() = default;
  // Whether this process computes the update of Gauss point k.
  virtual bool computes(int k) const = 0;
  // Fills in the responses and trial states of the points other processes computed (a
  // collective: every process calls it after its own updates).
  virtual void exchange(std::span<MaterialResponse> responses, std::span<MaterialState> trial,
                        bool with_tangent) const = 0;
};

}  // namespace fdem::fem
