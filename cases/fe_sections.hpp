#pragma once
// The FE sections of a case file (docs/theory.md §10): "mesh", "materials" and "boundary",
// declared once here and shared by every case kind that has an FE region (pure FE,
// surface coupling, FE²). Each read_* declares its keys through core::Section, so the
// same code reads a case, checks it and prints the reference (`fdem describe`).
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/params.hpp"
#include "fem/loads.hpp"
#include "fem/material.hpp"
#include "fem/mesh_generators.hpp"
#include "fem/model.hpp"
#include "fem/mohr_coulomb.hpp"
#include "fem/newton_solver.hpp"
#include "fem/second_gradient.hpp"
#include "fem/time_function.hpp"

namespace fdem::cases {

struct BoxSet {
  std::string name;
  std::vector<double> box;
};
struct MeshSpec {
  std::string generator, element, integration, file;
  fem::RectangleSpec rect;
  fem::AnnulusSpec ann;
  std::vector<BoxSet> boxes;
};

// A material model provided by another module (e.g. the FE² RVE material): `read`
// declares and reads its keys from the material's section and returns how to build it.
using MaterialMaker = std::function<std::shared_ptr<const fem::Material>()>;
struct MaterialModel {
  std::string name;  // value of "model"
  std::function<MaterialMaker(core::Section&)> read;
};

struct MaterialSpec {
  std::string name, model, elements;
  double E = 0, nu = 0, rho = 0;
  fem::MohrCoulombParams mc;
  MaterialMaker make;  // set for the models of a MaterialModel
  std::string json_path;
};
struct FunctionSpec {
  std::string kind;
  double value = 0, t_ramp = 1;
  std::vector<double> t, v;
  fem::TimeFunction make() const;
};
struct BoundarySpec {
  std::string type, set, component, where;
  Vec2 traction{0, 0};
  FunctionSpec f;
  bool geostatic_only = false;  // held in the geostatic solve only, released for the run
};

// Node sets whose mean displacement and summed internal force (reaction) go to /series.
struct ProbeSpec {
  std::string name, set, where;
};
struct Probe {
  std::string name;
  std::vector<int> nodes;
};

FunctionSpec read_function(core::Section& s, const std::string& unit,
                           std::optional<double> fallback);
MeshSpec read_mesh_section(core::Section& root);
std::vector<MaterialSpec> read_materials_section(core::Section& root,
                                                 std::span<const MaterialModel> extra = {});
std::vector<BoundarySpec> read_boundary_section(core::Section& root);
// The "probes" list of an "output" section.
std::vector<ProbeSpec> read_probes(core::Section& output);
// Displacement control of the static solver ("static.control"): the controlled quantity
// is the mean displacement of a node set along x, y or the outward radial direction.
struct ControlSpec {
  bool enabled = false;
  std::string set, component = "y", where;
  double from = 0, increment = 0, min = 0, max = 0, end = 0;
};
// Second-gradient regularization of the static solver ("static.second_gradient",
// docs/theory.md §3 "Second-gradient regularization").
struct SecondGradientSpec {
  bool enabled = false;
  double modulus = 0;  // D of eq. 3.23
  std::string where;   // file: path, for messages
};
// The "static" section (Newton-Raphson settings) with a case kind's own defaults;
// `residual_help` is appended to the help of tol_residual. With second_gradient, the
// section also has the second_gradient key (a case kind that offers it).
fem::NewtonOptions read_static_section(core::Section& root, const fem::NewtonOptions& defaults,
                                       bool& log_iterations, ControlSpec& control,
                                       const std::string& residual_help = "",
                                       SecondGradientSpec* second_gradient = nullptr);
// The second-gradient model of a spec for the model (nullptr if not enabled); InputError
// naming the key if the mesh is not all Q8.
std::unique_ptr<fem::SecondGradient> make_second_gradient(const SecondGradientSpec& spec,
                                                          const fem::FeModel& model);
// Fills the control fields of `o` from `spec` for the mesh (weights 1/n per controlled dof).
void apply_control(const ControlSpec& spec, const fem::Mesh& mesh, fem::NewtonOptions& o);

fem::Mesh build_mesh(const MeshSpec& ms, const std::string& case_path);
// The quadrature the mesh section asks for ("integration").
fem::Integration mesh_integration(const MeshSpec& ms);
// plane: "strain" or "stress".
std::unique_ptr<fem::FeModel> build_fe_model(const MeshSpec& ms,
                                             const std::vector<MaterialSpec>& materials,
                                             const std::string& plane,
                                             const std::string& case_path);
std::vector<Probe> make_probes(const std::vector<ProbeSpec>& specs, const fem::Mesh& mesh);
// Appends the step's Newton figures to out.series: iterations, cuts, residual (relative,
// of the accepted iterate) and stalled (1: accepted at the noise floor, static.accept_residual).
template <class Output>
void write_step_report(Output& out, const fem::NewtonStepReport& r) {
  out.series("iterations", r.iterations);
  out.series("cuts", r.cuts);
  out.series("residual", r.residual);
  out.series("stalled", r.stalled ? 1 : 0);
}
// Appends <name>_ux, _uy (mean displacement), _fx, _fy (summed internal force) and, if v is
// given, _vx, _vy of every probe to out.series(name, value).
template <class Output>
void write_probes(Output& out, const std::vector<Probe>& probes, std::span<const double> u,
                  std::span<const double> f, std::span<const double> v = {}) {
  for (const auto& p : probes) {
    double ux = 0, uy = 0, fx = 0, fy = 0, vx = 0, vy = 0;
    for (int n : p.nodes) {
      ux += u[2 * n];
      uy += u[2 * n + 1];
      fx += f[2 * n];
      fy += f[2 * n + 1];
    }
    out.series(p.name + "_ux", ux / p.nodes.size());
    out.series(p.name + "_uy", uy / p.nodes.size());
    out.series(p.name + "_fx", fx);
    out.series(p.name + "_fy", fy);
    if (v.empty()) continue;
    for (int n : p.nodes) {
      vx += v[2 * n];
      vy += v[2 * n + 1];
    }
    out.series(p.name + "_vx", vx / p.nodes.size());
    out.series(p.name + "_vy", vy / p.nodes.size());
  }
}

// Which conditions with geostatic_only a load set takes: Refuse (a run without a geostatic
// start: InputError naming the field), Run (left out: released), Static (held).
enum class GeostaticUse { Refuse, Run, Static };
fem::Loads build_loads(const std::vector<BoundarySpec>& boundary, Vec2 gravity,
                       const fem::Mesh& mesh, GeostaticUse use = GeostaticUse::Refuse);

}  // namespace fdem::cases
