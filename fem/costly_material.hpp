#pragma once
// A material whose update costs far more than an element's arithmetic (the FE² RVE
// material, docs/theory.md §6). The model finds these materials once, when it is built
// (FeModel::costly_materials); the force loops then update every Gauss point on its own, in
// parallel with a dynamic schedule, and the Newton solver uses the hooks below to spend
// fewer of these updates. Ordinary materials implement only fem::Material.
#include "fem/material.hpp"
#include "fem/point_exchange.hpp"

namespace fdem::fem {

class CostlyMaterial : public Material {
 public:
  // A tangent that costs far more than the stress (the FE² perturbation tangent: three more
  // RVE solves per Gauss point). The Newton solver then updates without the tangent, checks
  // convergence, and only when it has to iterate calls update() again with the same dH and
  // want_tangent; such a material must answer that second call without redoing the stress.
  virtual bool tangent_on_demand() const = 0;
  // A material may answer update() with a prediction instead of its full computation (the
  // FE² linear shortcut). The Newton solver accepts an iterate only after confirming it:
  // predicted() says whether some point's last update was a prediction; with
  // set_exact(true) every update is computed for real (a point already computed at the same
  // increment may reuse it); then the residual is checked again.
  virtual bool predicted() const = 0;
  virtual void set_exact(bool on) const = 0;
  // Updates spread over processes (point_exchange.hpp); nullptr: this process computes all.
  virtual const PointExchange* exchange() const { return nullptr; }
  // A new attempt at a load step begins (the first, or the retry after a cut): what a
  // material remembers of the iterates of an earlier attempt no longer applies (the FE²
  // warm starts from a point's last iterate).
  virtual void begin_attempt() const {}
};

}  // namespace fdem::fem
