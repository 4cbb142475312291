// The FE sections of a case file: see fe_sections.hpp.
#include "cases/fe_sections.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include "cases/memory_checks.hpp"
#include "core/error.hpp"
#include "fem/gmsh_reader.hpp"
#include "fem/linear_elastic.hpp"

namespace fdem::cases {
namespace fs = std::filesystem;
using core::Range;
using core::Section;
using namespace fdem::fem;

namespace {
ElementType element_type(const std::string& s) {
  if (s == "T3") return ElementType::T3;
  if (s == "T6") return ElementType::T6;
  if (s == "Q4") return ElementType::Q4;
  return ElementType::Q8;
}

}  // namespace

TimeFunction FunctionSpec::make() const {
  if (kind == "ramp") return TimeFunction::ramp(value, t_ramp);
  if (kind == "table") return TimeFunction::table(t, v);
  return TimeFunction::constant(value);
}

FunctionSpec read_function(Section& s, const std::string& unit, std::optional<double> fallback) {
  FunctionSpec f;
  f.kind = s.choice("function", {"constant", "ramp", "table"}, "constant",
                    "time/load-factor function of the value: constant, ramp from 0 at t = 0 to "
                    "value at t_ramp, or piecewise-linear table (t, v)");
  if (s.describing() || f.kind != "table")
    f.value = s.real("value", fallback, Range::any(), unit,
                     "amplitude (constant and ramp); required except for traction (default 1)");
  if (s.describing() || f.kind == "ramp")
    f.t_ramp =
        s.real("t_ramp", 1.0, Range::positive(), "s", "end of the ramp (time or load factor)");
  if (s.describing() || f.kind == "table") {
    f.t = s.real_list("table_t", 2, Range::non_negative(), "s", "table times, increasing");
    f.v = s.real_list("table_v", 2, Range::any(), unit, "table values, one per time");
    if (!s.describing()) {
      if (f.t.size() != f.v.size()) s.fail("table_v", "needs as many entries as table_t");
      for (std::size_t i = 1; i < f.t.size(); ++i)
        if (!(f.t[i] > f.t[i - 1])) s.fail("table_t", "times must be strictly increasing");
    }
  }
  return f;
}

MeshSpec read_mesh_section(Section& root) {
  MeshSpec out;
  {
    Section m = root.child("mesh", true, "the mesh: a structured generator or a Gmsh file");
    auto& ms = out;
    ms.generator = m.choice("generator", {"rectangle", "annulus", "gmsh"}, std::nullopt,
                            "rectangle (T3/T6/Q4/Q8), quarter annulus (Q4/Q8) or a Gmsh 4.1 file");
    ms.integration =
        m.choice("integration", {"default", "reduced", "full"}, "default",
                 "Gauss rule: default (T3 1, T6 3, Q4 2x2, Q8 2x2 reduced), full (Q8 3x3)");
    if (m.describing() || ms.generator != "gmsh")
      ms.element =
          m.choice("element", {"T3", "T6", "Q4", "Q8"}, "Q8", "element type of a generated mesh");
    if (m.describing() || ms.generator == "rectangle") {
      auto& r = ms.rect;
      r.origin = m.vec2("origin", Vec2(0, 0), Range::any(), "m", "rectangle: lower-left corner");
      r.lx = m.real("lx", std::nullopt, Range::positive(), "m", "rectangle: width");
      r.ly = m.real("ly", std::nullopt, Range::positive(), "m", "rectangle: height");
      r.nx = static_cast<int>(
          m.integer("nx", std::nullopt, Range::closed(1, 1e5), "rectangle: elements along x"));
      r.ny = static_cast<int>(
          m.integer("ny", std::nullopt, Range::closed(1, 1e5), "rectangle: elements along y"));
      r.grading_x = m.real("grading_x", 1.0, Range::closed(0.01, 100), "",
                           "rectangle: last/first element width");
      r.grading_y = m.real("grading_y", 1.0, Range::closed(0.01, 100), "",
                           "rectangle: last/first element height");
      if (m.describing() || m.has("top_profile"))
        r.top_profile = m.real_list(
            "top_profile", 4, Range::any(), "m",
            "rectangle, optional: top surface x0, y0, x1, y1, ... (x increasing, above the "
            "origin): each node column is stretched up to it, e.g. a slope; ly is unused");
      if (m.describing() || m.has("right_profile"))
        r.right_profile = m.real_list(
            "right_profile", 4, Range::any(), "m",
            "rectangle, optional: right side x0, y0, x1, y1, ... (y increasing, right of the "
            "origin): each node row is stretched out to it, e.g. a slope face; lx is unused");
      if (!m.describing() && !r.top_profile.empty() && !r.right_profile.empty())
        m.fail("right_profile", "a top_profile or a right_profile, not both");
      if (!m.describing() && (r.top_profile.size() % 2 != 0 || r.right_profile.size() % 2 != 0))
        m.fail(r.top_profile.size() % 2 ? "top_profile" : "right_profile",
               "needs pairs x, y (an even number of values)");
    }
    if (m.describing() || ms.generator == "annulus") {
      auto& a = ms.ann;
      a.r_inner = m.real("r_inner", std::nullopt, Range::positive(), "m", "annulus: inner radius");
      a.r_outer = m.real("r_outer", std::nullopt, Range::positive(), "m",
                         "annulus: outer radius (> r_inner)");
      a.n_radial = static_cast<int>(m.integer("n_radial", std::nullopt, Range::closed(1, 1e4),
                                              "annulus: elements along the radius"));
      a.n_angular = static_cast<int>(m.integer("n_angular", std::nullopt, Range::closed(1, 1e4),
                                               "annulus: elements along the quarter circle"));
      a.grading = m.real("grading", 1.0, Range::closed(0.01, 100), "",
                         "annulus: outer/inner radial element size");
      if (!m.describing() && !(a.r_outer > a.r_inner))
        m.fail("r_outer", "must be larger than r_inner = " + std::to_string(a.r_inner));
    }
    if (m.describing() || ms.generator == "gmsh")
      ms.file =
          m.text("file", std::nullopt, "gmsh: .msh file (4.1 ASCII), relative to the case file");
    for (auto& b : m.children("sets", false,
                              "extra node and edge sets: nodes inside an axis-aligned box "
                              "(and the boundary edges whose nodes all are); also an element "
                              "set of the elements whose corner centroid is inside (for a "
                              "material's elements)")) {
      BoxSet bs;
      bs.name = b.text("name", std::nullopt, "set name");
      bs.box = b.reals("box", 4, std::nullopt, Range::any(), "m", "[x_min, y_min, x_max, y_max]");
      b.finish();
      ms.boxes.push_back(bs);
    }
    m.finish();
    if (!m.describing()) {
      // Before anything is allocated: a mesh the machine cannot hold, then the index limit.
      check_mesh_memory(ms, m.file());
      if (ms.generator == "rectangle" && ms.rect.nx * static_cast<double>(ms.rect.ny) > 5e6)
        m.fail("nx", "more than 5e6 elements");
    }
  }
  return out;
}

std::vector<MaterialSpec> read_materials_section(Section& root,
                                                 std::span<const MaterialModel> extra) {
  std::vector<MaterialSpec> out;
  for (auto& s : root.children("materials", true, "materials, each on a set of elements")) {
    MaterialSpec mt;
    mt.json_path = s.path();
    mt.name = s.text("name", "material", "name (for messages)");
    std::vector<std::string> models = {"elastic", "mohr_coulomb"};
    std::string help = "linear elastic, or Mohr-Coulomb (Drucker-Prager plane-strain match)";
    for (const auto& m : extra) {
      models.push_back(m.name);
      help += ", or " + m.name;
    }
    mt.model = s.choice("model", models, "elastic", help);
    mt.elements = s.text("elements", "all", "element set the material applies to");
    const bool builtin = mt.model == "elastic" || mt.model == "mohr_coulomb";
    if (s.describing() || builtin) {
      mt.E = s.real("E", std::nullopt, Range::positive(), "Pa",
                    "Young's modulus (elastic, mohr_coulomb)");
      mt.nu = s.real("nu", 0.3, Range::half_open(-0.999, 0.5), "",
                     "Poisson's ratio (elastic, mohr_coulomb)");
      mt.rho = s.real("rho", 1000, Range::positive(), "kg/m^3", "density (elastic, mohr_coulomb)");
    }
    for (const auto& m : extra)
      if (s.describing() || mt.model == m.name) mt.make = m.read(s);
    if (s.describing() || mt.model == "mohr_coulomb") {
      auto& p = mt.mc;
      p.cohesion =
          s.real("cohesion", std::nullopt, Range::positive(), "Pa", "Mohr-Coulomb: cohesion c");
      p.friction_deg = s.real("friction_deg", 30.0, Range::half_open(0, 89), "deg",
                              "Mohr-Coulomb: friction angle phi");
      p.dilatancy_deg = s.real("dilatancy_deg", 0.0, Range::half_open(0, 89), "deg",
                               "Mohr-Coulomb: dilatancy angle psi <= phi");
      p.tension_cutoff =
          s.real("tension_cutoff", -1.0, Range::any(), "Pa",
                 "Mohr-Coulomb: mean-stress tension cut-off; < 0 puts it at the cone apex");
      if (!s.describing() && p.dilatancy_deg > p.friction_deg)
        s.fail("dilatancy_deg", "must not exceed friction_deg = " + std::to_string(p.friction_deg));
      p.softening_modulus = s.real(
          "softening_modulus", 0.0,
          Range{-std::numeric_limits<double>::infinity(), 0, false, false}, "Pa",
          "Mohr-Coulomb: dc/dkappa, linear cohesion softening with the accumulated plastic strain "
          "kappa (docs/theory.md eq. 3.32; 0: perfect plasticity); a softening material needs "
          "static.second_gradient for mesh-independent bands");
      p.residual_cohesion = s.real("residual_cohesion", 0.0, Range::non_negative(), "Pa",
                                   "Mohr-Coulomb: cohesion softening stops at this value");
      if (!s.describing() && p.residual_cohesion > p.cohesion)
        s.fail("residual_cohesion", "must not exceed cohesion = " + std::to_string(p.cohesion));
      if (!s.describing() && p.softening_modulus < 0) {
        try {
          const MohrCoulomb check(p);
        } catch (const InputError& e) {
          s.fail("softening_modulus", e.what());
        }
      }
    }
    s.finish();
    out.push_back(mt);
  }
  return out;
}

std::vector<BoundarySpec> read_boundary_section(Section& root) {
  std::vector<BoundarySpec> out;
  for (auto& s : root.children("boundary", false, "boundary conditions and loads on named sets")) {
    BoundarySpec b;
    b.where = s.file() + ": " + s.key_path("set");
    b.type = s.choice("type", {"displacement", "velocity", "pressure", "traction", "absorbing"},
                      std::nullopt,
                      "prescribed displacement/velocity of a node set component, or pressure "
                      "(positive pushes on the surface)/traction on an edge set, or absorbing: "
                      "viscous Lysmer-Kuhlemeyer dashpots rho c_p, rho c_s on an edge set "
                      "(explicit analyses), so that waves leave through it");
    b.set = s.text("set", std::nullopt,
                   "node set (displacement, velocity) or edge set (pressure, traction, absorbing)");
    const bool dof = b.type == "displacement" || b.type == "velocity";
    if (s.describing() || dof)
      b.component =
          s.choice("component", {"x", "y"}, std::nullopt, "displacement/velocity: component");
    if (s.describing() || dof)
      b.geostatic_only = s.boolean(
          "geostatic_only", false,
          "displacement: holds the set only in the geostatic solve of a surface-coupled run "
          "(explicit.start = geostatic); in the run the set is free and carries its geostatic "
          "reaction as a constant force (a far-field edge that is absorbing in the run)");
    if (s.describing() || b.type == "traction")
      b.traction = s.vec2("traction", std::nullopt, Range::any(), "Pa",
                          "traction: vector, times the function value");
    if (b.type == "absorbing" && !s.describing()) {  // no value: the material sets the dashpots
      s.finish();
      out.push_back(b);
      continue;
    }
    b.f = read_function(s,
                        b.type == "displacement" ? "m"
                        : b.type == "velocity"   ? "m/s"
                        : b.type == "pressure"   ? "Pa"
                                                 : "",
                        b.type == "traction" ? std::optional<double>(1.0) : std::nullopt);
    s.finish();
    out.push_back(b);
  }
  return out;
}

std::vector<ProbeSpec> read_probes(Section& s) {
  std::vector<ProbeSpec> out;
  for (auto& p : s.children("probes", false,
                            "node sets whose mean displacement and summed internal force "
                            "(reaction) go to /series")) {
    ProbeSpec ps;
    ps.name = p.text("name", std::nullopt, "series prefix: <name>_ux, _uy, _fx, _fy");
    ps.set = p.text("set", std::nullopt, "node set");
    ps.where = p.file() + ": " + p.key_path("set");
    p.finish();
    out.push_back(ps);
  }
  return out;
}

void apply_control(const ControlSpec& spec, const Mesh& mesh, NewtonOptions& o) {
  if (!spec.enabled) return;
  if (spec.increment == 0) throw InputError(spec.where + ".increment: must not be 0");
  if (spec.end * spec.increment <= 0)
    throw InputError(spec.where + ".end: must lie beyond 0 in the direction of the increment (" +
                     std::to_string(spec.end) + " with increment " +
                     std::to_string(spec.increment) + ")");
  const auto& nodes = node_set(mesh, spec.set, spec.where + ".set");
  o.control_weights.assign(2 * mesh.nodes.size(), 0.0);
  const double w = 1.0 / static_cast<double>(nodes.size());
  for (int n : nodes) {
    const Vec2& x = mesh.nodes[n];
    if (spec.component == "x")
      o.control_weights[2 * n] += w;
    else if (spec.component == "y")
      o.control_weights[2 * n + 1] += w;
    else {
      const double r = x.norm();
      if (!(r > 0))
        throw InputError(spec.where + ".component: radial, but node " + std::to_string(n) +
                         " is at the origin");
      o.control_weights[2 * n] += w * x[0] / r;
      o.control_weights[2 * n + 1] += w * x[1] / r;
    }
  }
  o.control_from = spec.from;
  o.control_increment = spec.increment;
  o.control_min = spec.min;
  o.control_max = spec.max;
  o.control_end = spec.end;
}

std::vector<Probe> make_probes(const std::vector<ProbeSpec>& specs, const Mesh& mesh) {
  std::vector<Probe> out;
  for (const auto& p : specs) out.push_back({p.name, node_set(mesh, p.set, p.where)});
  return out;
}

NewtonOptions read_static_section(Section& root, const NewtonOptions& d, bool& log_iterations,
                                  ControlSpec& control, const std::string& residual_help,
                                  SecondGradientSpec* second_gradient) {
  Section s = root.child("static", false, "quasi-static Newton-Raphson settings");
  NewtonOptions o = d;
  o.dt = s.real("dt", d.dt, Range::positive(), "s", "first load step (pseudo-time)");
  o.dt_min =
      s.real("dt_min", d.dt_min, Range::positive(), "s", "smallest load step before the run fails");
  o.dt_max = s.real("dt_max", d.dt_max, Range::non_negative(), "s", "largest load step (0: = dt)");
  o.easy_iterations = static_cast<int>(
      s.integer("easy_iterations", d.easy_iterations, Range::closed(0, 1000),
                "a step accepted in at most this many iterations lets the next grow"));
  o.growth = s.real("growth", d.growth, Range::closed(1, 10), "",
                    "growth factor of the next step after an easy one");
  o.max_iterations =
      static_cast<int>(s.integer("max_iterations", d.max_iterations, Range::closed(1, 1000),
                                 "Newton iterations before a step is cut"));
  o.stagnation_iterations = static_cast<int>(
      s.integer("stagnation_iterations", d.stagnation_iterations, Range::closed(0, 1000),
                "a step whose residual has not fallen below 0.9 times its best for this many "
                "iterations is cut "
                "(0: off)"));
  o.accept_residual = s.real("accept_residual", d.accept_residual, Range::closed(0, 0.5), "",
                             "noise floor: a step that stagnates or runs out of iterations is "
                             "accepted when its relative residual is at "
                             "most this (0: off, cut); the next step starts from what is left");
  o.tol_residual = s.real("tol_residual", d.tol_residual, Range::positive(), "",
                          "relative residual tolerance" + residual_help);
  o.tol_displacement = s.real("tol_displacement", d.tol_displacement, Range::positive(), "",
                              "relative correction tolerance");
  o.extrapolate_predictor = s.choice("predictor", {"tangent", "extrapolate"},
                                     d.extrapolate_predictor ? "extrapolate" : "tangent",
                                     "first iterate of a step: tangent solve with the prescribed "
                                     "increments, or the last accepted "
                                     "increment scaled by the step ratio") == "extrapolate";
  log_iterations = s.boolean("log_iterations", false, "print every Newton iteration");
  control.enabled = s.has("control");
  {
    Section k = s.child(
        "control", false,
        "displacement control from t = from on (NewtonOptions::control_weights): each step "
        "prescribes the increment of a node set's mean displacement and the load level t is "
        "found with it, so a load past a limit point can be followed (t may decrease)");
    control.where = k.file() + ": " + k.path();
    const bool required = control.enabled || k.describing();  // required keys of a present section
    control.set = k.text("set", required ? std::nullopt : std::optional<std::string>(""),
                         "node set whose mean displacement is controlled");
    control.component = k.choice("component", {"x", "y", "radial"}, "y",
                                 "x, y, or radial (outward from the origin)");
    control.from = k.real("from", 0.0, Range::non_negative(), "s",
                          "pseudo-time at which control starts (load control before)");
    control.increment =
        k.real("increment", required ? std::nullopt : std::optional<double>(0.0), Range::any(), "m",
               "first increment of the controlled displacement per step (its sign: the direction)");
    control.min = k.real("min", 0.0, Range::non_negative(), "m",
                         "smallest |increment| before the run fails (0: 1e-4 |increment|)");
    control.max =
        k.real("max", 0.0, Range::non_negative(), "m", "largest |increment| (0: |increment|)");
    control.end = k.real("end", 0.0, Range::any(), "m",
                         "the run ends once the controlled displacement passes this value");
    k.finish();
  }
  if (second_gradient) {
    SecondGradientSpec& g = *second_gradient;
    g.enabled = s.has("second_gradient");
    Section k = s.child(
        "second_gradient", false,
        "local second-gradient regularization (mixed Q8 element of Matsushima et al. 2002; "
        "docs/theory.md): adds an internal length to the material model so that shear bands "
        "have a width of their own, not the mesh's; Q8 meshes only");
    g.where = k.file() + ": " + k.path();
    const bool required = g.enabled || k.describing();
    g.modulus = k.real("modulus", required ? std::nullopt : std::optional<double>(0.0),
                       Range::positive(), "N",
                       "second-gradient modulus D (double stress D grad psi, eq. 3.23): internal "
                       "length sqrt(D/E); a band in a material softening at H < 0 is about 2 pi "
                       "sqrt(D/|H|) wide (eq. 3.29)");
    k.finish();
  }
  s.finish();
  return o;
}

std::unique_ptr<fem::SecondGradient> make_second_gradient(const SecondGradientSpec& spec,
                                                          const FeModel& model) {
  if (!spec.enabled) return nullptr;
  try {
    return std::make_unique<fem::SecondGradient>(model, fem::SecondGradientLaw{spec.modulus});
  } catch (const InputError& e) {
    throw InputError(spec.where + ": " + e.what());
  }
}

// ---- building ----
Mesh build_mesh(const MeshSpec& ms, const std::string& case_path) {
  Mesh m;
  if (ms.generator == "rectangle") {
    RectangleSpec r = ms.rect;
    r.type = element_type(ms.element);
    try {
      m = rectangle_mesh(r);
    } catch (const InputError& e) {
      throw InputError(case_path + ": $.mesh: " + e.what());
    }
  } else if (ms.generator == "annulus") {
    AnnulusSpec a = ms.ann;
    a.type = element_type(ms.element);
    if (a.type != ElementType::Q4 && a.type != ElementType::Q8)
      throw InputError(case_path + ": $.mesh.element: the annulus generator makes Q4 or Q8 only");
    m = quarter_annulus_mesh(a);
  } else {
    fs::path p = ms.file;
    if (p.is_relative()) p = fs::path(case_path).parent_path() / p;
    m = read_gmsh(p.string());
  }
  const auto fe = free_edges(m);
  for (const auto& b : ms.boxes) {
    auto in = [&](int n) {
      const Vec2 x = m.nodes[n];
      const double tol = 1e-9 * (1 + std::abs(b.box[2] - b.box[0]) + std::abs(b.box[3] - b.box[1]));
      return x[0] >= b.box[0] - tol && x[0] <= b.box[2] + tol && x[1] >= b.box[1] - tol &&
             x[1] <= b.box[3] + tol;
    };
    std::vector<int> nodes;
    for (int n = 0; n < m.n_nodes(); ++n)
      if (in(n)) nodes.push_back(n);
    if (nodes.empty())
      throw InputError(case_path + ": $.mesh.sets: set \"" + b.name + "\": no node inside the box");
    std::vector<Edge> edges;
    for (const auto& e : fe)
      if (in(e[0]) && in(e[1]) && (e[2] < 0 || in(e[2]))) edges.push_back(e);
    m.node_sets[b.name] = nodes;
    m.edge_sets[b.name] = edges;
    // And the elements whose corner centroid is inside (a material zone, e.g. a weak seed),
    // unless the mesh has an element set of that name.
    std::vector<int> elements;
    for (int e = 0; e < m.n_elements(); ++e) {
      const auto c = m.element(e);
      const int nc = is_triangle(m.type(e)) ? 3 : 4;
      Vec2 x = Vec2::Zero();
      for (int a = 0; a < nc; ++a) x += m.nodes[c[a]] / nc;
      if (x[0] >= b.box[0] && x[0] <= b.box[2] && x[1] >= b.box[1] && x[1] <= b.box[3])
        elements.push_back(e);
    }
    if (!elements.empty() && !m.element_sets.count(b.name)) m.element_sets[b.name] = elements;
  }
  return m;
}

Integration mesh_integration(const MeshSpec& ms) {
  return ms.integration == "full"      ? Integration::Full
         : ms.integration == "reduced" ? Integration::Reduced
                                       : Integration::Default;
}

std::unique_ptr<FeModel> build_fe_model(const MeshSpec& ms,
                                        const std::vector<MaterialSpec>& materials,
                                        const std::string& plane, const std::string& case_path) {
  Mesh mesh = build_mesh(ms, case_path);
  std::vector<std::shared_ptr<const Material>> mats;
  std::vector<int> em(mesh.n_elements(), -1);
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const auto& s = materials[i];
    if (s.make) {
      mats.push_back(s.make());
    } else if (s.model == "elastic") {
      mats.push_back(std::make_shared<LinearElastic>(
          s.E, s.nu, s.rho, plane == "stress" ? PlaneMode::Stress : PlaneMode::Strain));
    } else {
      if (plane == "stress")
        throw InputError(
            case_path + ": " + s.json_path +
            ".model: mohr_coulomb is plane strain only ($.analysis.plane = \"stress\")");
      MohrCoulombParams p = s.mc;
      p.E = s.E;
      p.nu = s.nu;
      p.rho = s.rho;
      mats.push_back(std::make_shared<MohrCoulomb>(p));
    }
    auto it = mesh.element_sets.find(s.elements);
    if (it == mesh.element_sets.end()) {
      std::string known;
      for (const auto& [k, v] : mesh.element_sets) known += (known.empty() ? "" : ", ") + k;
      throw InputError(case_path + ": " + s.json_path + ".elements: unknown element set \"" +
                       s.elements + "\" in mesh " + mesh.source + " (known element sets: " + known +
                       ")");
    }
    for (int e : it->second) em[e] = static_cast<int>(i);
  }
  for (int e = 0; e < mesh.n_elements(); ++e)
    if (em[e] < 0)
      throw InputError(case_path + ": $.materials: element " + std::to_string(e) + " of mesh " +
                       mesh.source + " has no material");
  try {
    return std::make_unique<FeModel>(std::move(mesh), mesh_integration(ms), mats, em);
  } catch (const InputError& e) {
    throw InputError(case_path + ": $.mesh: " + e.what());
  }
}

Loads build_loads(const std::vector<BoundarySpec>& boundary, Vec2 gravity, const Mesh& mesh,
                  GeostaticUse use) {
  Loads l;
  l.gravity = gravity;
  for (const auto& b : boundary) {
    if (b.geostatic_only && use == GeostaticUse::Refuse)
      throw InputError(b.where +
                       ": geostatic_only: only surface-coupled runs with "
                       "explicit.start = \"geostatic\" release a set after a geostatic solve");
    if (b.geostatic_only && use == GeostaticUse::Run) continue;
    if (b.type == "absorbing") {
      if (use == GeostaticUse::Static) continue;  // dashpots: explicit only
      l.absorbing.push_back(edge_set(mesh, b.set, b.where));
    } else if (b.type == "displacement" || b.type == "velocity") {
      l.dirichlet.push_back({node_set(mesh, b.set, b.where), b.component == "x" ? 0 : 1,
                             b.type == "velocity", b.f.make()});
    } else {
      EdgeLoad e;
      e.kind = b.type == "pressure" ? EdgeLoad::Kind::Pressure : EdgeLoad::Kind::Traction;
      e.edges = edge_set(mesh, b.set, b.where);
      e.traction = b.traction;
      e.scale = b.f.make();
      l.edge_loads.push_back(e);
    }
  }
  return l;
}

}  // namespace fdem::cases
