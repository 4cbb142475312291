// `fdem run` for pure-FE case files (DESIGN.md §3, §10): reads the case (every key
// declared once through core::Section), builds mesh, materials and loads, runs the
// quasi-static Newton solver or the explicit solver, writes run.h5 + run.xmf.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "core/progress.hpp"
#include "fem/explicit_solver.hpp"
#include "fem/fe_output.hpp"
#include "fem/gmsh_reader.hpp"
#include "fem/linear_elastic.hpp"
#include "fem/mesh_generators.hpp"
#include "fem/mohr_coulomb.hpp"
#include "fem/newton_solver.hpp"

namespace fdem::cases {
namespace {
namespace fs = std::filesystem;
using core::Range;
using core::Section;
using namespace fdem::fem;

ElementType element_type(const std::string& s) {
  if (s == "T3") return ElementType::T3;
  if (s == "T6") return ElementType::T6;
  if (s == "Q4") return ElementType::Q4;
  return ElementType::Q8;
}

// ---- case description (plain data) ----
struct BoxSet { std::string name; std::vector<double> box; };
struct MeshSpec {
  std::string generator, element, integration, file;
  RectangleSpec rect;
  AnnulusSpec ann;
  std::vector<BoxSet> boxes;
};
struct MaterialSpec {
  std::string name, model, elements;
  double E = 0, nu = 0, rho = 0;
  MohrCoulombParams mc;
  std::string json_path;
};
struct FunctionSpec {
  std::string kind;
  double value = 0, t_ramp = 1;
  std::vector<double> t, v;
  TimeFunction make() const {
    if (kind == "ramp") return TimeFunction::ramp(value, t_ramp);
    if (kind == "table") return TimeFunction::table(t, v);
    return TimeFunction::constant(value);
  }
};
struct BoundarySpec {
  std::string type, set, component, where;
  Vec2 traction{0, 0};
  FunctionSpec f;
};
struct ProbeSpec { std::string name, set, where; };
struct CaseSpec {
  std::string title;
  MeshSpec mesh;
  std::vector<MaterialSpec> materials;
  std::vector<BoundarySpec> boundary;
  std::string type, plane;
  Vec2 gravity{0, 0};
  double t_end = 1;
  NewtonOptions newton;
  ExplicitOptions expl;
  int every = 1, series_every = 1;
  std::vector<ProbeSpec> probes;
  bool log_iterations = false;
};

FunctionSpec read_function(Section& s, const std::string& unit, std::optional<double> fallback) {
  FunctionSpec f;
  f.kind = s.choice("function", {"constant", "ramp", "table"}, "constant",
                    "time/load-factor function of the value: constant, ramp from 0 at t = 0 to "
                    "value at t_ramp, or piecewise-linear table (t, v)");
  if (s.describing() || f.kind != "table")
    f.value = s.real("value", fallback, Range::any(), unit,
                     "amplitude (constant and ramp); required except for traction (default 1)");
  if (s.describing() || f.kind == "ramp")
    f.t_ramp = s.real("t_ramp", 1.0, Range::positive(), "s", "end of the ramp (time or load factor)");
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

CaseSpec read_case(Section& root) {
  CaseSpec c;
  c.title = root.text("title", "", "one-line description of the case");
  {
    Section m = root.child("mesh", true, "the mesh: a structured generator or a Gmsh file");
    auto& ms = c.mesh;
    ms.generator = m.choice("generator", {"rectangle", "annulus", "gmsh"}, std::nullopt,
                            "rectangle (T3/T6/Q4/Q8), quarter annulus (Q4/Q8) or a Gmsh 4.1 file");
    ms.integration = m.choice("integration", {"default", "reduced", "full"}, "default",
                              "Gauss rule: default (T3 1, T6 3, Q4 2x2, Q8 2x2 reduced), full (Q8 3x3)");
    if (m.describing() || ms.generator != "gmsh")
      ms.element = m.choice("element", {"T3", "T6", "Q4", "Q8"}, "Q8", "element type of a generated mesh");
    if (m.describing() || ms.generator == "rectangle") {
      auto& r = ms.rect;
      r.origin = m.vec2("origin", Vec2(0, 0), Range::any(), "m", "rectangle: lower-left corner");
      r.lx = m.real("lx", std::nullopt, Range::positive(), "m", "rectangle: width");
      r.ly = m.real("ly", std::nullopt, Range::positive(), "m", "rectangle: height");
      r.nx = static_cast<int>(m.integer("nx", std::nullopt, Range::closed(1, 1e5), "rectangle: elements along x"));
      r.ny = static_cast<int>(m.integer("ny", std::nullopt, Range::closed(1, 1e5), "rectangle: elements along y"));
      r.grading_x = m.real("grading_x", 1.0, Range::closed(0.01, 100), "", "rectangle: last/first element width");
      r.grading_y = m.real("grading_y", 1.0, Range::closed(0.01, 100), "", "rectangle: last/first element height");
      if (!m.describing() && (r.nx * static_cast<double>(r.ny) > 5e6)) m.fail("nx", "more than 5e6 elements");
    }
    if (m.describing() || ms.generator == "annulus") {
      auto& a = ms.ann;
      a.r_inner = m.real("r_inner", std::nullopt, Range::positive(), "m", "annulus: inner radius");
      a.r_outer = m.real("r_outer", std::nullopt, Range::positive(), "m", "annulus: outer radius (> r_inner)");
      a.n_radial = static_cast<int>(m.integer("n_radial", std::nullopt, Range::closed(1, 1e4), "annulus: elements along the radius"));
      a.n_angular = static_cast<int>(m.integer("n_angular", std::nullopt, Range::closed(1, 1e4), "annulus: elements along the quarter circle"));
      a.grading = m.real("grading", 1.0, Range::closed(0.01, 100), "", "annulus: outer/inner radial element size");
      if (!m.describing() && !(a.r_outer > a.r_inner))
        m.fail("r_outer", "must be larger than r_inner = " + std::to_string(a.r_inner));
    }
    if (m.describing() || ms.generator == "gmsh")
      ms.file = m.text("file", std::nullopt, "gmsh: .msh file (4.1 ASCII), relative to the case file");
    for (auto& b : m.children("sets", false,
                              "extra node and edge sets: nodes inside an axis-aligned box "
                              "(and the boundary edges whose nodes all are)")) {
      BoxSet bs;
      bs.name = b.text("name", std::nullopt, "set name");
      bs.box = b.reals("box", 4, std::nullopt, Range::any(), "m", "[x_min, y_min, x_max, y_max]");
      b.finish();
      ms.boxes.push_back(bs);
    }
    m.finish();
  }
  c.plane = "strain";
  {
    Section a = root.child("analysis", true, "what to solve");
    c.type = a.choice("type", {"static", "explicit"}, std::nullopt,
                      "static: quasi-static Newton in pseudo-time; explicit: central-difference dynamics");
    c.plane = a.choice("plane", {"strain", "stress"}, "strain", "plane strain or plane stress (elastic only)");
    c.gravity = a.vec2("gravity", Vec2(0, 0), Range::any(), "m/s^2", "body force per unit mass");
    c.t_end = a.real("t_end", 1.0, Range::positive(), "s", "end time (static: final load factor)");
    a.finish();
  }
  for (auto& s : root.children("materials", true, "materials, each on a set of elements")) {
    MaterialSpec mt;
    mt.json_path = s.path();
    mt.name = s.text("name", "material", "name (for messages)");
    mt.model = s.choice("model", {"elastic", "mohr_coulomb"}, "elastic",
                        "linear elastic, or Mohr-Coulomb (Drucker-Prager plane-strain match)");
    mt.elements = s.text("elements", "all", "element set the material applies to");
    mt.E = s.real("E", std::nullopt, Range::positive(), "Pa", "Young's modulus");
    mt.nu = s.real("nu", 0.3, Range::half_open(-0.999, 0.5), "", "Poisson's ratio");
    mt.rho = s.real("rho", 1000, Range::positive(), "kg/m^3", "density");
    if (s.describing() || mt.model == "mohr_coulomb") {
      auto& p = mt.mc;
      p.cohesion = s.real("cohesion", std::nullopt, Range::positive(), "Pa", "Mohr-Coulomb: cohesion c");
      p.friction_deg = s.real("friction_deg", 30.0, Range::half_open(0, 89), "deg", "Mohr-Coulomb: friction angle phi");
      p.dilatancy_deg = s.real("dilatancy_deg", 0.0, Range::half_open(0, 89), "deg", "Mohr-Coulomb: dilatancy angle psi <= phi");
      p.tension_cutoff = s.real("tension_cutoff", -1.0, Range::any(), "Pa",
                                "Mohr-Coulomb: mean-stress tension cut-off; < 0 puts it at the cone apex");
      if (!s.describing() && p.dilatancy_deg > p.friction_deg)
        s.fail("dilatancy_deg", "must not exceed friction_deg = " + std::to_string(p.friction_deg));
    }
    s.finish();
    c.materials.push_back(mt);
  }
  for (auto& s : root.children("boundary", false, "boundary conditions and loads on named sets")) {
    BoundarySpec b;
    b.where = s.file() + ": " + s.key_path("set");
    b.type = s.choice("type", {"displacement", "velocity", "pressure", "traction"}, std::nullopt,
                      "prescribed displacement/velocity of a node set component, or pressure "
                      "(positive pushes on the surface)/traction on an edge set");
    b.set = s.text("set", std::nullopt, "node set (displacement, velocity) or edge set (pressure, traction)");
    const bool dof = b.type == "displacement" || b.type == "velocity";
    if (s.describing() || dof)
      b.component = s.choice("component", {"x", "y"}, std::nullopt, "displacement/velocity: component");
    if (s.describing() || b.type == "traction")
      b.traction = s.vec2("traction", std::nullopt, Range::any(), "Pa", "traction: vector, times the function value");
    b.f = read_function(s, b.type == "displacement" ? "m" : b.type == "velocity" ? "m/s" : b.type == "pressure" ? "Pa" : "",
                        b.type == "traction" ? std::optional<double>(1.0) : std::nullopt);
    s.finish();
    c.boundary.push_back(b);
  }
  {
    Section s = root.child("static", false, "quasi-static Newton-Raphson settings");
    auto& o = c.newton;
    o.dt = s.real("dt", 0.1, Range::positive(), "s", "first load step (pseudo-time)");
    o.dt_min = s.real("dt_min", 1e-5, Range::positive(), "s", "smallest load step before the run fails");
    o.dt_max = s.real("dt_max", 0.0, Range::non_negative(), "s", "largest load step (0: = dt)");
    o.max_iterations = static_cast<int>(s.integer("max_iterations", 25, Range::closed(1, 1000), "Newton iterations before a step is cut"));
    o.tol_residual = s.real("tol_residual", 1e-8, Range::positive(), "", "relative residual tolerance");
    o.tol_displacement = s.real("tol_displacement", 1e-8, Range::positive(), "", "relative correction tolerance");
    c.log_iterations = s.boolean("log_iterations", false, "print every Newton iteration");
    s.finish();
  }
  {
    Section s = root.child("explicit", false, "explicit central-difference settings");
    auto& o = c.expl;
    o.dt = s.real("dt", 0.0, Range::non_negative(), "s", "time step; 0 = safety x stable limit; larger than the limit is refused");
    o.safety = s.real("safety", 0.9, Range::half_open(0.01, 1.0 + 1e-12), "", "fraction of the stable step when dt = 0");
    o.rayleigh_alpha = s.real("rayleigh_alpha", 0.0, Range::non_negative(), "1/s", "mass-proportional damping");
    o.rayleigh_beta = s.real("rayleigh_beta", 0.0, Range::non_negative(), "s", "stiffness-proportional damping");
    s.finish();
  }
  {
    Section s = root.child("output", false, "what to write");
    c.every = static_cast<int>(s.integer("every", 1, Range::closed(1, 1e9), "write fields every this many steps (and the last)"));
    c.series_every = static_cast<int>(s.integer("series_every", 1, Range::closed(1, 1e9), "explicit: append to /series every this many steps"));
    for (auto& p : s.children("probes", false, "node sets whose mean displacement and summed internal force (reaction) go to /series")) {
      ProbeSpec ps;
      ps.name = p.text("name", std::nullopt, "series prefix: <name>_ux, _uy, _fx, _fy");
      ps.set = p.text("set", std::nullopt, "node set");
      ps.where = p.file() + ": " + p.key_path("set");
      p.finish();
      c.probes.push_back(ps);
    }
    s.finish();
  }
  root.finish();
  return c;
}

// ---- building ----
Mesh build_mesh(const MeshSpec& ms, const std::string& case_path) {
  Mesh m;
  if (ms.generator == "rectangle") {
    RectangleSpec r = ms.rect;
    r.type = element_type(ms.element);
    m = rectangle_mesh(r);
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
      return x[0] >= b.box[0] - tol && x[0] <= b.box[2] + tol && x[1] >= b.box[1] - tol && x[1] <= b.box[3] + tol;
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
  }
  return m;
}

std::unique_ptr<FeModel> build_model(const CaseSpec& c, const std::string& case_path) {
  Mesh mesh = build_mesh(c.mesh, case_path);
  std::vector<std::shared_ptr<const Material>> mats;
  std::vector<int> em(mesh.n_elements(), -1);
  for (std::size_t i = 0; i < c.materials.size(); ++i) {
    const auto& s = c.materials[i];
    if (s.model == "elastic") {
      mats.push_back(std::make_shared<LinearElastic>(
          s.E, s.nu, s.rho, c.plane == "stress" ? PlaneMode::Stress : PlaneMode::Strain));
    } else {
      if (c.plane == "stress")
        throw InputError(case_path + ": " + s.json_path + ".model: mohr_coulomb is plane strain only ($.analysis.plane = \"stress\")");
      MohrCoulombParams p = s.mc;
      p.E = s.E; p.nu = s.nu; p.rho = s.rho;
      mats.push_back(std::make_shared<MohrCoulomb>(p));
    }
    auto it = mesh.element_sets.find(s.elements);
    if (it == mesh.element_sets.end()) {
      std::string known;
      for (const auto& [k, v] : mesh.element_sets) known += (known.empty() ? "" : ", ") + k;
      throw InputError(case_path + ": " + s.json_path + ".elements: unknown element set \"" + s.elements +
                       "\" in mesh " + mesh.source + " (known element sets: " + known + ")");
    }
    for (int e : it->second) em[e] = static_cast<int>(i);
  }
  for (int e = 0; e < mesh.n_elements(); ++e)
    if (em[e] < 0)
      throw InputError(case_path + ": $.materials: element " + std::to_string(e) + " of mesh " +
                       mesh.source + " has no material");
  Integration integ = c.mesh.integration == "full" ? Integration::Full
                      : c.mesh.integration == "reduced" ? Integration::Reduced
                                                        : Integration::Default;
  try {
    return std::make_unique<FeModel>(std::move(mesh), integ, mats, em);
  } catch (const InputError& e) {
    throw InputError(case_path + ": $.mesh: " + e.what());
  }
}

Loads build_loads(const CaseSpec& c, const Mesh& mesh) {
  Loads l;
  l.gravity = c.gravity;
  for (const auto& b : c.boundary) {
    if (b.type == "displacement" || b.type == "velocity") {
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

struct Probe { std::string name; std::vector<int> nodes; };

void write_probes(FeOutput& out, const std::vector<Probe>& probes, std::span<const double> u,
                  std::span<const double> f, std::span<const double> v = {}) {
  for (const auto& p : probes) {
    double ux = 0, uy = 0, fx = 0, fy = 0, vx = 0, vy = 0;
    for (int n : p.nodes) { ux += u[2 * n]; uy += u[2 * n + 1]; fx += f[2 * n]; fy += f[2 * n + 1]; }
    out.series(p.name + "_ux", ux / p.nodes.size());
    out.series(p.name + "_uy", uy / p.nodes.size());
    out.series(p.name + "_fx", fx);
    out.series(p.name + "_fy", fy);
    if (v.empty()) continue;
    for (int n : p.nodes) { vx += v[2 * n]; vy += v[2 * n + 1]; }
    out.series(p.name + "_vx", vx / p.nodes.size());
    out.series(p.name + "_vy", vy / p.nodes.size());
  }
}

int run_static(const CaseSpec& c, const FeModel& model, const Loads& loads,
               const std::vector<Probe>& probes, FeOutput& out, const RunOptions& opts,
               const std::string& label) {
  NewtonOptions o = c.newton;
  o.t_end = c.t_end;
  NewtonSolver s(model, loads, o);
  if (c.log_iterations) s.log = [](const std::string& m) { std::fprintf(stderr, "  %s\n", m.c_str()); };
  core::Progress progress(label, 0, opts.progress);
  long long step = 0;
  auto record = [&](const NewtonStepReport& r) {
    out.series("time", s.time());
    out.series("iterations", r.iterations);
    out.series("cuts", r.cuts);
    write_probes(out, probes, s.displacement(), s.internal_force());
  };
  record(NewtonStepReport{});
  out.write_fields(0.0, s.displacement(), {}, s.states());
  try {
    while (!s.finished()) {
      const auto r = s.step();
      ++step;
      record(r);
      if (opts.progress)
        std::fprintf(stderr, "[%s] step %lld t=%.6g dt=%.3g: %d iterations%s\n", label.c_str(), step,
                     r.t, r.dt, r.iterations, r.cuts ? (", " + std::to_string(r.cuts) + " cuts").c_str() : "");
      if (step % c.every == 0 || s.finished()) out.write_fields(s.time(), s.displacement(), {}, s.states());
      if (core::interrupted()) {
        out.write_fields(s.time(), s.displacement(), {}, s.states());
        out.status("interrupted");
        out.close();
        std::fprintf(stderr, "[%s] interrupted at t=%g; output in %s is complete up to here\n",
                     label.c_str(), s.time(), opts.out_dir.c_str());
        return 130;
      }
    }
  } catch (const RunError&) {
    out.write_fields(s.time(), s.displacement(), {}, s.states());
    out.status("failed");
    out.close();
    throw;
  }
  progress.finish(step, s.time());
  return 0;
}

int run_explicit(const CaseSpec& c, ExplicitSolver& s, const std::vector<Probe>& probes,
                 FeOutput& out, const RunOptions& opts, const std::string& label) {
  const auto nsteps = static_cast<long long>(std::ceil(c.t_end / s.dt() - 1e-9));
  std::fprintf(stderr, "[%s] explicit: dt=%.4g s (stable limit %.4g s), %lld steps\n", label.c_str(),
               s.dt(), s.critical_dt(), nsteps);
  out.series("dt", s.dt());
  out.series("dt_critical", s.critical_dt());
  core::Progress progress(label, nsteps, opts.progress);
  auto record = [&]() {
    const auto& e = s.energies();
    out.series("time", s.time());
    out.series("kinetic", e.kinetic);
    out.series("strain", e.internal);
    out.series("external_work", e.external);
    out.series("damping", e.damping);
    out.series("energy_balance", e.balance());
    write_probes(out, probes, s.displacement(), s.internal_force(), s.velocity());
  };
  auto fields = [&]() { out.write_fields(s.time(), s.displacement(), s.velocity(), s.states()); };
  record();
  fields();
  for (long long n = 1; n <= nsteps; ++n) {
    s.step();
    const bool f_out = n % c.every == 0 || n == nsteps, s_out = n % c.series_every == 0 || n == nsteps;
    if ((f_out || s_out) && !s.finite()) {
      out.status("failed");
      out.close();
      throw RunError("explicit run became unstable (non-finite displacement) at step " +
                     std::to_string(n) + ", t=" + std::to_string(s.time()) + " s");
    }
    if (s_out) record();
    if (f_out) fields();
    progress.update(n, s.time());
    if (core::interrupted()) {
      record();
      fields();
      out.status("interrupted");
      out.close();
      std::fprintf(stderr, "[%s] interrupted at step %lld; output in %s is complete up to here\n",
                   label.c_str(), n, opts.out_dir.c_str());
      return 130;
    }
  }
  progress.finish(nsteps, s.time());
  return 0;
}

}  // namespace

int run_fem_case(const core::Json& root, const RunOptions& opts) {
  Section sec(root, opts.case_path);
  const CaseSpec c = read_case(sec);
  auto model = build_model(c, opts.case_path);
  const Loads loads = build_loads(c, model->mesh());
  std::vector<Probe> probes;
  for (const auto& p : c.probes) probes.push_back({p.name, node_set(model->mesh(), p.set, p.where)});
  const std::string label = fs::path(opts.case_path).parent_path().filename().string();
  // The explicit solver refuses a too-large step before any output exists.
  std::unique_ptr<ExplicitSolver> expl;
  if (c.type == "explicit") expl = std::make_unique<ExplicitSolver>(*model, loads, c.expl);
  std::fprintf(stderr, "[%s] %s: %d %s elements, %d nodes, %d Gauss points, %s analysis, %d thread(s)\n",
               label.c_str(), c.title.c_str(), model->n_elements(),
               element_name(model->mesh().type).c_str(), model->n_nodes(), model->n_points(),
               c.type.c_str(), omp_get_max_threads());
  FeOutput out(opts.out_dir, *model, opts.case_path, opts.case_text, omp_get_max_threads());
  const int rc = c.type == "static" ? run_static(c, *model, loads, probes, out, opts, label)
                                    : run_explicit(c, *expl, probes, out, opts, label);
  if (rc == 0) {
    out.status("completed");
    out.close();
    std::fprintf(stderr, "[%s] done: %s/run.h5 (+ run.xmf)\n", label.c_str(), opts.out_dir.c_str());
  }
  return rc;
}

std::string describe_fem_case() {
  std::vector<core::ParamDoc> docs;
  Section s = Section::describing(&docs);
  read_case(s);
  return "A case file with a \"mesh\" section is a pure-FE run (DESIGN.md §3).\n\n" +
         core::docs_markdown(docs);
}

}  // namespace fdem::cases
