// `fdem run` for bridging-zone FE + DEM case files (docs/theory.md §5, §10): an FE region
// (mesh, materials, boundary: cases/fe_sections.hpp), a DEM region (particles, contact:
// cases/dem_sections.hpp) and the "bridging" zone where they overlap (zone, weights,
// constraint flavour), advanced by one explicit loop (bridging::BridgingCoupling). Every key
// is declared once through core::Section (`fdem describe bridging`). Output: one run.h5 +
// run.xmf with the mesh fields and the disks (bridging::BridgingOutput).
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "cases/dem_sections.hpp"
#include "cases/fe_sections.hpp"
#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/interrupt.hpp"
#include "core/progress.hpp"
#include "coupling/bridging/bridging_coupling.hpp"
#include "coupling/bridging/bridging_output.hpp"
#include "dem/lattice_continuum.hpp"
#include "dem/lattice_strip.hpp"

namespace fdem::cases {
namespace {
namespace fs = std::filesystem;
using core::Range;
using core::Section;

struct ZoneSpec {
  std::string shape;  // box | polygon | edges
  Vec2 lo{0, 0}, hi{0, 0};
  std::string fe_side = "left";
  std::vector<Vec2> outline, fe_line, dem_line;
  std::string fe_edges, dem_edges;
  std::string where;
};

struct PulseSpec {
  double amplitude = 0, center = 0, sigma = 0, wavelength = 0, speed = 0, measure_time = 0;
  double measure_from = -1e300;
  double reference_length = 0;
};

struct BridgingCase {
  std::string title;
  MeshSpec mesh;
  std::vector<MaterialSpec> materials;
  std::vector<BoundarySpec> boundary;
  ParticlesSection particles;
  dem::ContactParams contact;
  std::optional<double> skin;
  double bond_gap = 0.01;
  bool match_lattice = true, match_strip = false, abrupt = false;
  std::string constraint = "particle", profile = "cubic";
  double w_min = 0.05, remap_fraction = 0.25;
  std::vector<ZoneSpec> zones;
  PulseSpec pulse;
  double dt = 0, safety = 0.9, t_end = 0;
  std::int64_t every = 100, series_every = 10;
};

std::vector<Vec2> points(Section& s, const char* key, bool required) {
  std::vector<Vec2> out;
  if (s.describing()) {
    s.real_list(key, 0, Range::any(), "m", "list of points [[x, y], ...]");
    return out;
  }
  const core::Json* j = s.raw(key);
  if (!j) {
    if (required) s.fail(key, "is required");
    return out;
  }
  if (!j->is_array()) s.fail(key, "must be a list of [x, y] points");
  for (const auto& p : *j) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      s.fail(key, "must be a list of [x, y] points");
    out.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return out;
}

ZoneSpec read_zone(Section s) {
  ZoneSpec z;
  z.where = s.file() + ": " + s.path();
  z.shape = s.choice("shape", {"box", "polygon", "edges"}, "box",
                     "the band: a box, a polygon, or the strip between two FE edge sets");
  if (s.describing() || z.shape == "box") {
    z.lo = s.vec2("lo", s.describing() ? std::optional<Vec2>{} : std::nullopt, Range::any(), "m",
                  "box: lower-left corner");
    z.hi = s.vec2("hi", std::nullopt, Range::any(), "m", "box: upper-right corner");
    z.fe_side = s.choice("fe_side", {"left", "right", "bottom", "top"}, "left",
                         "box: the side that faces the FE region");
    if (!s.describing() && !(z.hi.x() > z.lo.x() && z.hi.y() > z.lo.y()))
      s.fail("hi", "must lie above and right of lo");
  }
  if (s.describing() || z.shape == "polygon") {
    z.outline = points(s, "outline", z.shape == "polygon");
    z.fe_line = points(s, "fe_line", z.shape == "polygon");
    z.dem_line = points(s, "dem_line", z.shape == "polygon");
  }
  if (s.describing() || z.shape == "edges") {
    z.fe_edges = s.text("fe_edges", z.shape == "edges" ? std::optional<std::string>{} : "",
                        "edges: edge set of the mesh on the FE side of the band");
    z.dem_edges = s.text("dem_edges", z.shape == "edges" ? std::optional<std::string>{} : "",
                         "edges: edge set of the mesh on the DEM side of the band");
  }
  s.finish();
  return z;
}

BridgingCase read_case(Section& root, const std::string& case_dir) {
  BridgingCase c;
  c.title = root.text("title", "", "one-line description of the case");
  root.text("description", "", "free text");
  c.mesh = read_mesh_section(root);
  c.materials = read_materials_section(root);
  c.boundary = read_boundary_section(root);
  c.particles =
      read_particles(root.child("particles", true, "the disks"), case_dir, ParticleSources{true});
  c.contact =
      read_contact(root.child("contact", true, "disk-disk contact law (bonded at the start)"));
  {
    Section s = root.child("dem", false, "DEM settings");
    if (s.has("skin") || s.describing())
      c.skin = s.real("skin", 1e-4, Range::positive(), "m", "Verlet skin", "0.2 mean radius");
    c.bond_gap = s.real("bond_gap_tolerance", 0.01, Range::non_negative(), "",
                        "disk pairs whose gap is below this fraction of the smaller radius get "
                        "bonded at the start");
    s.finish();
  }
  {
    Section s = root.child("bridging", true, "the bridging zone (docs/theory.md §5)");
    c.constraint = s.choice("constraint", {"particle", "nodal"}, "particle",
                            "velocity tie: one multiplier per disk (strong) or per FE node (weak)");
    c.profile = s.choice("profile", {"linear", "cubic"}, "cubic",
                         "energy weight across the band (cubic: smoothstep)");
    c.w_min = s.real("w_min", 0.05, Range{0.0, 0.5, true, true}, "",
                     "floor of the mass weights max(alpha, w_min)");
    c.remap_fraction =
        s.real("remap_fraction", 0.25, Range::positive(), "",
               "locate the disks again when one slipped this fraction of its element");
    c.match_lattice =
        s.boolean("match_lattice", true,
                  "FE elastic materials take the continuum equivalent (E, nu, rho) of "
                  "the bonded hexagonal lattice (particles.source = hexagonal)");
    c.match_strip = s.boolean(
        "match_strip", false,
        "with match_lattice: the continuum of the free lattice strip (particles.hexagonal.rows "
        "rows, dem/lattice_strip.hpp) over the height of the FE rectangle, not of the bulk "
        "lattice: a thin strip's long waves then meet one impedance on both sides");
    c.abrupt = s.boolean("abrupt", false,
                         "baseline without overlap: no weights; the disks of the zones (a thin "
                         "band on the FE edge) are tied to the FE field");
    for (auto& z : s.children("zones", true, "the bands (one or more)"))
      c.zones.push_back(read_zone(z));
    s.finish();
  }
  {
    Section s = root.child("pulse", false,
                           "initial right-going packet in the FE: v_x = A exp(-(x-c)^2/(2 s^2)) "
                           "cos(2 pi (x-c)/lambda), strain -v_x/speed");
    c.pulse.amplitude = s.real("amplitude", 0.0, Range::any(), "m/s", "A (0: no pulse)");
    c.pulse.center = s.real("center", 0.0, Range::any(), "m", "c");
    c.pulse.sigma = s.real("sigma", 1.0, Range::positive(), "m", "s, the envelope width");
    c.pulse.wavelength =
        s.real("wavelength", 0.0, Range::non_negative(), "m", "lambda (0: a plain Gaussian)");
    c.pulse.speed = s.real("speed", 0.0, Range::non_negative(), "m/s",
                           "wave speed (0: sqrt(E / ((1 - nu^2) rho)), long waves in a strip)");
    c.pulse.measure_time =
        s.real("measure_time", 0.0, Range::non_negative(), "s",
               "time at which R_E = 2 x FE kinetic energy outside the zone / initial energy is "
               "reported (0: not)");
    c.pulse.measure_from = s.real("measure_from", -1e300, Range::any(), "m",
                                  "R_E counts the FE nodes outside the zone with x >= this");
    c.pulse.reference_length =
        s.real("reference_length", 0.0, Range::non_negative(), "m",
               "> 0: an all-FE reference bar (the rectangle mesh lengthened by this along x, "
               "unweighted) runs alongside, and R_E is the kinetic energy of the difference of the "
               "two FE velocity fields, which leaves out the FE strip's own dispersion (0: none)");
    s.finish();
  }
  {
    Section s = root.child("explicit", false, "the coupled time step");
    c.dt = s.real("dt", 0.0, Range::non_negative(), "s",
                  "time step; 0 = safety x the smaller of the FE and DEM limits (weighted)");
    c.safety = s.real("safety", 0.9, Range{0.0, 1.0, true, false}, "", "used when dt = 0");
    s.finish();
  }
  {
    Section s = root.child("time", true, "run length");
    c.t_end = s.real("t_end", std::nullopt, Range::positive(), "s", "end time");
    s.finish();
  }
  {
    Section s = root.child("output", false, "what to write");
    c.every =
        s.integer("every", 100, Range::closed(1, 1e12), "steps between snapshots (and the last)");
    c.series_every =
        s.integer("series_every", 10, Range::closed(1, 1e12), "steps between rows of /series");
    s.finish();
  }
  root.finish();
  return c;
}

bridging::Band make_band(const ZoneSpec& z, const fem::Mesh& mesh) {
  if (z.shape == "box") {
    const bridging::BoxSide side = z.fe_side == "left"    ? bridging::BoxSide::Left
                                   : z.fe_side == "right" ? bridging::BoxSide::Right
                                   : z.fe_side == "top"   ? bridging::BoxSide::Top
                                                          : bridging::BoxSide::Bottom;
    return bridging::box_band(z.lo, z.hi, side);
  }
  if (z.shape == "polygon") return bridging::polygon_band(z.outline, z.fe_line, z.dem_line);
  auto chain = [&](const std::string& name, const char* key) {
    std::vector<bridging::Segment> segs;
    for (const auto& e : fem::edge_set(mesh, name, z.where + "." + key))
      segs.push_back({mesh.nodes[e[0]], mesh.nodes[e[1]]});
    return segs;
  };
  return bridging::chain_band(chain(z.fe_edges, "fe_edges"), chain(z.dem_edges, "dem_edges"),
                              z.where);
}

// Initial packet: the long-wave mode of a strip with free sides, travelling in +x:
// v_x(x), the axial strain e = -v_x / c, the lateral strain -nu/(1 - nu) e (sigma_yy = 0 in
// plane strain) about the strip's mid-height y_c, and its rate.
void set_pulse(fem::ExplicitSolver& fe, const PulseSpec& p, double c, double nu) {
  const auto& X = fe.model().mesh().nodes;
  auto v = [&](double x) {
    const double s = x - p.center;
    const double carrier = p.wavelength > 0 ? std::cos(2 * kPi * s / p.wavelength) : 1.0;
    return p.amplitude * std::exp(-0.5 * s * s / (p.sigma * p.sigma)) * carrier;
  };
  double ylo = 1e300, yhi = -1e300;
  for (const auto& x : X) {
    ylo = std::min(ylo, x.y());
    yhi = std::max(yhi, x.y());
  }
  const double yc = 0.5 * (ylo + yhi), k = nu / (1 - nu), hx = 1e-6 * p.sigma;
  std::vector<double> vel(2 * X.size(), 0.0), u(2 * X.size(), 0.0);
  const double x0 = p.center - 10 * p.sigma;
  for (std::size_t a = 0; a < X.size(); ++a) {
    const double xa = X[a].x(), y = X[a].y() - yc;
    const double dvdx = (v(xa + hx) - v(xa - hx)) / (2 * hx);
    vel[2 * a] = v(xa);
    vel[2 * a + 1] = -k * y * dvdx;
    const double x = std::max(xa, x0);
    const int n = 2000;  // Simpson: u_x(x) = -(1/c) int_{x0}^{x} v
    const double h = (x - x0) / n;
    double sum = v(x0) + v(x);
    for (int q = 1; q < n; ++q) sum += (q % 2 ? 4 : 2) * v(x0 + q * h);
    u[2 * a] = -(sum * h / 3) / c;
    u[2 * a + 1] = -k * y * (-v(xa) / c);
  }
  fe.set_velocity(vel);
  fe.set_displacement(u);
}

void write_series(bridging::BridgingOutput& out, const bridging::BridgingCoupling& cp,
                  double ke_outside) {
  const auto e = cp.energies();
  const std::pair<const char*, double> row[] = {
      {"time", cp.time()},
      {"step", static_cast<double>(cp.steps())},
      {"fe_kinetic", e.fe_kinetic},
      {"fe_potential", e.fe_potential},
      {"dem_kinetic", e.dem_kinetic},
      {"dem_potential", e.dem_potential},
      {"e_star", e.star()},
      {"fe_external_work", e.fe_external_work},
      {"fe_kinetic_outside_zone", ke_outside},
      {"constraint_residual", cp.constraint_residual()},
      {"remaps", static_cast<double>(cp.remaps())},
      {"momentum_x", cp.momentum().x()},
      {"momentum_y", cp.momentum().y()},
  };
  for (const auto& [name, v] : row) out.series(name, v);
}

double fe_kinetic_outside(const fem::ExplicitSolver& fe, const bridging::BridgingZone& zone,
                          double x_from = -1e300) {
  const auto v = fe.velocity();
  const auto m = fe.nodal_mass();
  const auto& X = fe.model().mesh().nodes;
  double k = 0;
  for (std::size_t a = 0; a < X.size(); ++a)
    if (!zone.contains(X[a]) && X[a].x() >= x_from)
      k += 0.5 * m[2 * a] * (v[2 * a] * v[2 * a] + v[2 * a + 1] * v[2 * a + 1]);
  return k;
}

// The all-FE reference of the wave benchmark: the FE rectangle lengthened along x, unweighted,
// with the same pulse and step. Its velocity field minus the coupled one, on the FE nodes
// left of the zone, is what the zone reflected: the FE strip's own dispersion (the part of
// the initial packet that is not its discrete long-wave mode, and what lags behind) is in
// both fields and cancels.
struct ReferenceBar {
  std::unique_ptr<fem::FeModel> model;
  std::unique_ptr<fem::ExplicitSolver> solver;
  std::vector<int> node_of;  // coupled mesh node -> reference node

  ReferenceBar(const BridgingCase& c, const std::string& path, const fem::ExplicitSolver& fe,
               double dt) {
    if (c.mesh.generator != "rectangle")
      throw InputError(path + ": $.pulse.reference_length needs $.mesh.generator = rectangle");
    MeshSpec ms = c.mesh;
    const double h = ms.rect.lx / ms.rect.nx;
    ms.rect.nx += static_cast<int>(std::ceil(c.pulse.reference_length / h));
    ms.rect.lx = h * ms.rect.nx;
    model = build_fe_model(ms, c.materials, "strain", path);
    const fem::Loads loads = build_loads(c.boundary, Vec2(0, 0), model->mesh());
    fem::ExplicitOptions eo;
    eo.check_dt = false;
    solver = std::make_unique<fem::ExplicitSolver>(*model, loads, eo);
    solver->set_time_step(dt);
    const auto& mat = c.materials.front();
    const double speed =
        c.pulse.speed > 0 ? c.pulse.speed : std::sqrt(mat.E / ((1 - mat.nu * mat.nu) * mat.rho));
    set_pulse(*solver, c.pulse, speed, mat.nu);
    // Nodes by position (snapped to 1e-6 h): the reference mesh holds the coupled one's.
    const auto& X = fe.model().mesh().nodes;
    const auto& R = model->mesh().nodes;
    auto key = [&](const Vec2& p) {
      return std::pair{std::llround(p.x() / (1e-6 * h)), std::llround(p.y() / (1e-6 * h))};
    };
    std::map<std::pair<long long, long long>, int> by_position;
    for (std::size_t b = 0; b < R.size(); ++b) by_position[key(R[b])] = static_cast<int>(b);
    node_of.assign(X.size(), -1);
    for (std::size_t a = 0; a < X.size(); ++a) {
      const auto it = by_position.find(key(X[a]));
      if (it == by_position.end())
        throw InputError(path + ": $.pulse.reference_length: the lengthened mesh misses node " +
                         std::to_string(a) + " of the mesh");
      node_of[a] = it->second;
    }
  }

  // Kinetic energy of v - v_ref on the coupled mesh's nodes outside the zone with x >= x_from.
  double kinetic_difference(const fem::ExplicitSolver& fe, const bridging::BridgingZone& zone,
                            double x_from) const {
    const auto v = fe.velocity(), vr = solver->velocity();
    const auto m = fe.nodal_mass();
    const auto& X = fe.model().mesh().nodes;
    double k = 0;
    for (std::size_t a = 0; a < X.size(); ++a) {
      if (zone.contains(X[a]) || X[a].x() < x_from) continue;
      const auto b = static_cast<std::size_t>(node_of[a]);
      const double dx = v[2 * a] - vr[2 * b], dy = v[2 * a + 1] - vr[2 * b + 1];
      k += 0.5 * m[2 * a] * (dx * dx + dy * dy);
    }
    return k;
  }
};

}  // namespace

std::string describe_bridging_case() {
  std::vector<core::ParamDoc> docs;
  Section s = Section::describing(&docs);
  read_case(s, ".");
  return "A case file with a \"bridging\" section is a bridging-zone (Arlequin) FE + DEM run "
         "(docs/theory.md §5).\n\n" +
         core::docs_markdown(docs);
}

int run_bridging_case(const core::Json& root, const RunOptions& opts) {
  if (!opts.restart.empty())
    throw InputError("fdem run --restart: bridging-zone runs do not restart from checkpoints");
  const std::string& path = opts.case_path;
  const std::string case_dir = fs::path(path).parent_path().string();
  Section sec(root, path);
  BridgingCase c = read_case(sec, case_dir.empty() ? "." : case_dir);

  // DEM region first: the FE material may follow from the lattice.
  dem::DemSystem dem;
  build_particles(c.particles, dem.particles);
  if (dem.particles.size() == 0) throw InputError(path + ": $.particles: no disk");
  dem.law = dem::ContactLaw(c.contact);
  dem.track_energy = false;  // the coupled ledger (E*) replaces the DEM's own
  double rmean = 0;
  for (double r : dem.particles.r) rmean += r;
  rmean /= static_cast<double>(dem.particles.size());
  dem.skin = c.skin.value_or(0.2 * rmean);
  if (c.match_lattice) {
    if (c.particles.source != "hexagonal")
      throw InputError(path + ": $.bridging.match_lattice needs $.particles.source = hexagonal");
    if (c.match_strip && c.mesh.generator != "rectangle")
      throw InputError(path + ": $.bridging.match_strip needs $.mesh.generator = rectangle");
    const dem::HexLattice lattice{c.contact.kn, c.contact.kt, c.particles.hexagonal.radius,
                                  c.particles.density};
    dem::ContinuumEquivalent eq;
    try {
      eq = c.match_strip
               ? dem::hexagonal_strip_continuum(lattice, c.particles.hexagonal.rows, c.mesh.rect.ly)
               : dem::hexagonal_lattice_continuum(lattice);
    } catch (const InputError& e) {
      throw InputError(path + ": $.contact: " + e.what());
    }
    for (auto& m : c.materials)
      if (m.model == "elastic") {
        m.E = eq.young;
        m.nu = eq.poisson;
        m.rho = eq.density;
      }
    std::fprintf(stderr, "lattice continuum: E = %.6g Pa, nu = %.6g, rho = %.6g kg/m^3\n", eq.young,
                 eq.poisson, eq.density);
  }
  auto model = build_fe_model(c.mesh, c.materials, "strain", path);
  bridging::BridgingZone zone;
  zone.profile =
      c.profile == "linear" ? bridging::WeightProfile::Linear : bridging::WeightProfile::Cubic;
  zone.w_min = c.w_min;
  zone.where = path + ": $.bridging.zones";
  for (const auto& z : c.zones) zone.bands.push_back(make_band(z, model->mesh()));
  if (c.abrupt)
    bridging::check_zone(zone);
  else
    bridging::weight_fe_model(*model, zone);
  const fem::Loads loads = build_loads(c.boundary, Vec2(0, 0), model->mesh());
  fem::ExplicitOptions eo;
  eo.check_dt = false;  // checked by the coupling against the coupled limit
  fem::ExplicitSolver fe(*model, loads, eo);
  if (c.pulse.amplitude != 0) {
    const auto& mat = c.materials.front();
    const double speed =
        c.pulse.speed > 0 ? c.pulse.speed : std::sqrt(mat.E / ((1 - mat.nu * mat.nu) * mat.rho));
    set_pulse(fe, c.pulse, speed, mat.nu);
  }
  bridging::BridgingOptions bo;
  bo.constraint = c.constraint == "nodal" ? bridging::ConstraintKind::Nodal
                                          : bridging::ConstraintKind::Particle;
  bo.remap_fraction = c.remap_fraction;
  bo.dt = c.dt;
  bo.safety = c.safety;
  bo.abrupt = c.abrupt;
  bridging::BridgingCoupling cp(dem, fe, zone, bo);
  std::optional<ReferenceBar> ref;
  if (c.pulse.amplitude != 0 && c.pulse.reference_length > 0) ref.emplace(c, path, fe, cp.dt());
  cp.prepare();
  check_initial_overlaps(dem, c.particles, path);
  const std::int64_t bonds = dem.bond_contacts(c.bond_gap);
  dem.refresh_forces();

  const std::string label = fs::path(path).parent_path().filename().string();
  const auto nsteps = static_cast<std::int64_t>(std::ceil(c.t_end / cp.dt() - 1e-9));
  std::fprintf(stderr,
               "[%s] %s: %d %s elements, %zu disks (%zu in the zone), %lld bonds; %s constraint, "
               "%s weights; dt = %.4g s (FE limit %.4g s, DEM limit %.4g s); %lld steps, %d "
               "thread(s)\n",
               label.c_str(), c.title.c_str(), model->n_elements(),
               model->mesh().type_names().c_str(), dem.particles.size(), cp.zone_disks().size(),
               static_cast<long long>(bonds), c.constraint.c_str(), c.profile.c_str(), cp.dt(),
               cp.fe_dt_limit(), cp.dem_dt_limit(), static_cast<long long>(nsteps),
               omp_get_max_threads());
  bridging::BridgingOutput out(opts.out_dir, *model, path, opts.case_text, opts.threads);
  out.file().attribute("/meta", "dt", cp.dt());
  out.file().attribute("/meta", "constraint", c.constraint);
  out.file().attribute("/meta", "profile", c.profile);
  out.file().attribute("/meta", "zone_disks", static_cast<std::int64_t>(cp.zone_disks().size()));
  const double e0 = [&] {  // initial kinetic energy of the FE (the pulse)
    double k = 0;
    const auto v = fe.velocity_half();
    const auto m = fe.nodal_mass();
    for (std::size_t d = 0; d < v.size(); ++d) k += 0.5 * m[d] * v[d] * v[d];
    return k;
  }();
  write_series(out, cp, fe_kinetic_outside(fe, zone));
  out.snapshot(fe, dem, cp);
  core::Progress progress(label, nsteps, opts.progress);
  double r_e = -1;
  const auto n_measure = static_cast<std::int64_t>(std::llround(c.pulse.measure_time / cp.dt()));
  try {
    for (std::int64_t n = 1; n <= nsteps; ++n) {
      cp.step();
      if (ref) ref->solver->step();
      const bool s_out = n % c.series_every == 0 || n == nsteps,
                 f_out = n % c.every == 0 || n == nsteps;
      if (s_out) {
        write_series(out, cp, fe_kinetic_outside(fe, zone));
        if (!fe.finite() || !std::isfinite(cp.energies().star()))
          throw RunError("non-finite state at step " + std::to_string(n) + ": the run blew up");
      }
      if (n == n_measure && c.pulse.amplitude != 0) {
        // Kinetic energy = strain energy in a travelling wave: twice the kinetic is the total.
        // e0 counts the kinetic part only of the initial packet, which carries as much strain.
        r_e = (ref ? ref->kinetic_difference(fe, zone, c.pulse.measure_from)
                   : fe_kinetic_outside(fe, zone, c.pulse.measure_from)) /
              e0;
        out.file().attribute("/meta", "reflection_ratio", r_e);
      }
      if (f_out) out.snapshot(fe, dem, cp);
      progress.update(n, cp.time());
      if (core::interrupted()) {
        out.status("interrupted");
        out.close();
        return 130;
      }
    }
  } catch (const RunError&) {
    out.snapshot(fe, dem, cp);
    out.status("failed");
    out.close();
    throw;
  }
  progress.finish(nsteps, cp.time());
  const auto e = cp.energies();
  std::fprintf(stderr,
               "[%s] done: %s/run.h5 (+ run.xmf); E* = %.6g J/m, max |Gv| %.3g m/s, %lld remaps, "
               "constraint %.3g s%s\n",
               label.c_str(), opts.out_dir.c_str(), e.star(), cp.constraint_residual(),
               static_cast<long long>(cp.remaps()), cp.timers().constraint,
               r_e >= 0 ? (", R_E = " + core::fmt(r_e)).c_str() : "");
  out.status("completed");
  out.close();
  return 0;
}

}  // namespace fdem::cases
