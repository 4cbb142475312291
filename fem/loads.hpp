#pragma once
// Boundary conditions and loads on named sets (docs/theory.md §3): prescribed displacement or
// velocity per component, edge pressure and traction, gravity, absorbing edges. The assembled form
// turns them into a list of prescribed dofs and reference load vectors scaled by their time
// functions: f_ext(t) = sum_i s_i(t) F_i.
#include <functional>
#include <string>
#include <vector>

#include "fem/mesh.hpp"
#include "fem/model.hpp"
#include "fem/time_function.hpp"

namespace fdem::fem {

struct DirichletBC {
  std::vector<int> nodes;
  int component = 0;      // 0 = x, 1 = y
  bool velocity = false;  // prescribes the velocity (displacement = its time integral)
  TimeFunction f;
};

struct EdgeLoad {
  enum class Kind { Pressure, Traction };
  Kind kind = Kind::Pressure;
  std::vector<Edge> edges;  // oriented (element on the left)
  TimeFunction scale = TimeFunction::constant(1.0);
  Vec2 traction{0, 0};  // Traction: t = scale(t) * traction; Pressure: t = -scale(t) n
  // Optional traction field t(x, n) (replaces `traction`; scaled by `scale`).
  std::function<Vec2(const Vec2& x, const Vec2& n)> field;
};

// Constant or timed forces on single dofs, e.g. the reactions of supports that held the
// geostatic state and are released for the run (fem/geostatic.hpp).
struct NodalForce {
  std::vector<int> dofs;
  std::vector<double> values;  // N per unit thickness, times scale(t)
  TimeFunction scale = TimeFunction::constant(1.0);
};

// A moving ground behind absorbing edges (docs/theory.md eq. 3.35): the dashpots of the
// edges pull towards the ground velocity v_g(t), F_a = -C_a (v_a - v_g), so the edges also
// carry the input force C_a v_g(t). v_g is the outcrop velocity (twice the incident wave);
// the edges must also be in Loads::absorbing (add_ground_motion does both).
struct GroundMotion {
  std::vector<Edge> edges;
  TimeFunction vx = TimeFunction::constant(0.0), vy = TimeFunction::constant(0.0);
};

struct Loads {
  std::vector<DirichletBC> dirichlet;
  std::vector<EdgeLoad> edge_loads;
  Vec2 gravity{0, 0};  // m/s^2, body force rho g
  TimeFunction gravity_scale = TimeFunction::constant(1.0);
  // Edge sets with viscous absorbing dashpots (explicit solver only; absorbing_boundary.hpp).
  std::vector<std::vector<Edge>> absorbing;
  std::vector<NodalForce> nodal_forces;
  std::vector<GroundMotion> ground;
};

// Adds edges that absorb and carry a ground motion (to Loads::absorbing and Loads::ground).
void add_ground_motion(Loads& loads, std::vector<Edge> edges, TimeFunction vx, TimeFunction vy);

// Consistent nodal forces of a traction on edges: F_a = int N_a t ds (3-point Gauss on the
// isoparametric edge, so curved Q8 edges are exact for the geometry). Adds into f.
void add_edge_load(const Mesh& mesh, const EdgeLoad& load, double scale, std::vector<double>& f);

class AssembledLoads {
 public:
  AssembledLoads(const FeModel& model, const Loads& loads);
  // External force at time t (size n_dofs), overwritten.
  void external_force(double t, std::span<double> f) const;
  // Adds the external force at time t into f (no zeroing).
  void add_external_force(double t, std::span<double> f) const;
  // Prescribed dofs (sorted, unique; a dof named twice keeps the last condition).
  const std::vector<int>& prescribed_dofs() const { return dofs_; }
  // Prescribed displacement and velocity of prescribed dof i at time t.
  double displacement(std::size_t i, double t) const;
  double velocity(std::size_t i, double t) const;
  bool is_velocity(std::size_t i) const { return conds_[cond_of_[i]].velocity; }
  // free_index[dof] = index among the free dofs, or -1 if prescribed.
  const std::vector<int>& free_index() const { return free_index_; }
  int n_free() const { return n_free_; }

 private:
  struct Part {
    TimeFunction scale;
    std::vector<int> dofs;
    std::vector<double> values;
  };
  std::vector<Part> parts_;
  std::vector<DirichletBC> conds_;
  std::vector<int> dofs_, cond_of_, free_index_;
  int n_free_ = 0, n_dofs_ = 0;
};

}  // namespace fdem::fem
