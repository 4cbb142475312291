#pragma once
// The FE sections of a case file (DESIGN.md §10): "mesh", "materials" and "boundary",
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
#include "fem/time_function.hpp"

namespace fdem::cases {

struct BoxSet { std::string name; std::vector<double> box; };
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
};

FunctionSpec read_function(core::Section& s, const std::string& unit, std::optional<double> fallback);
MeshSpec read_mesh_section(core::Section& root);
std::vector<MaterialSpec> read_materials_section(core::Section& root,
                                                 std::span<const MaterialModel> extra = {});
std::vector<BoundarySpec> read_boundary_section(core::Section& root);

fem::Mesh build_mesh(const MeshSpec& ms, const std::string& case_path);
// plane: "strain" or "stress".
std::unique_ptr<fem::FeModel> build_fe_model(const MeshSpec& ms,
                                             const std::vector<MaterialSpec>& materials,
                                             const std::string& plane,
                                             const std::string& case_path);
fem::Loads build_loads(const std::vector<BoundarySpec>& boundary, Vec2 gravity,
                       const fem::Mesh& mesh);

}  // namespace fdem::cases
