// `fdem run` for surface-coupled FE + DEM case files (docs/theory.md §4, §10): an FE region
// (mesh, materials, boundary: cases/fe_sections.hpp), a DEM region (particles, contact:
// cases/dem_sections.hpp) and the "coupling" between them (interface edges, disk-edge
// contact law, DEM sub-steps, bonds made at the start), advanced by one explicit loop
// (coupling::SurfaceCoupling). Every key is declared once through core::Section, so the
// same code reads a case, checks it and prints the reference (`fdem describe surface`).
// Output: one run.h5 + run.xmf with the mesh fields and the disks (coupling::SurfaceOutput).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "cases/case_checks.hpp"
#include "cases/dem_sections.hpp"
#include "cases/fe_sections.hpp"
#include "cases/landslide_stages.hpp"
#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/interrupt.hpp"
#include "core/progress.hpp"
#include "core/run_checkpoint.hpp"
#include "coupling/coupling_checkpoint.hpp"
#include "coupling/surface_coupling.hpp"
#include "coupling/surface_output.hpp"
#include "dem/dem_checkpoint.hpp"
#include "fem/explicit_checkpoint.hpp"
#include "fem/explicit_solver.hpp"
#include "fem/geostatic.hpp"

namespace fdem::cases {
namespace {
namespace fs = std::filesystem;
using core::Range;
using core::Section;

struct SurfaceCase {
  std::string title;
  MeshSpec mesh;
  std::vector<MaterialSpec> materials;
  std::vector<BoundarySpec> boundary;
  std::string plane = "strain";
  Vec2 gravity{0, 0};
  double dt = 0, safety = 0.9, rayleigh_alpha = 0, rayleigh_beta = 0;
  bool geostatic = false;  // explicit.start = geostatic
  int geostatic_steps = 1;
  ParticlesSection particles;
  dem::ContactParams contact;  // disk-disk
  std::optional<double> skin;
  double local_damping = 0;
  bool bond = false;
  double bond_gap = 0.01;
  std::string interface_set;    // empty: every free edge
  dem::ContactParams edge_law;  // disk-edge
  int substeps = 1;
  bool bond_interface = false;
  double bond_interface_gap = 0.01;
  double t_end = 0;
  std::int64_t every = 100, series_every = 10, checkpoint_every = 0;
  double blowup_fraction = 0.25;
  std::vector<ProbeSpec> probes;
  LandslideSpec landslide;  // settle stage, trigger, runout measures, stop (cases/landslide)
};

bool has_bond_strengths(const dem::ContactParams& p) {
  return p.bond_normal_strength > 0 && p.bond_shear_strength > 0;
}

SurfaceCase read_case(Section& root, const std::string& case_dir) {
  SurfaceCase c;
  c.title = root.text("title", "", "one-line description of the case");
  root.text("description", "", "free text");
  // FE region.
  c.mesh = read_mesh_section(root);
  c.materials = read_materials_section(root);
  c.boundary = read_boundary_section(root);
  c.plane = root.choice("plane", {"strain", "stress"}, "strain",
                        "FE region: plane strain or plane stress");
  c.gravity = root.vec2("gravity", Vec2(0, 0), Range::any(), "m/s^2",
                        "gravity acceleration on the FE region and on the disks");
  {
    Section s = root.child("explicit", false,
                           "the explicit time step (FE step; DEM step = FE step / substeps)");
    c.dt = s.real(
        "dt", 0.0, Range::non_negative(), "s",
        "FE time step; 0 = safety x the smallest stable limit (FE with the disk-edge springs, "
        "substeps x DEM); larger than a limit is refused");
    c.safety = s.real("safety", 0.9, Range{0.0, 1.0, true, false}, "",
                      "fraction of the stable step when dt = 0");
    c.rayleigh_alpha =
        s.real("rayleigh_alpha", 0.0, Range::non_negative(), "1/s", "FE mass-proportional damping");
    c.rayleigh_beta = s.real("rayleigh_beta", 0.0, Range::non_negative(), "s",
                             "FE stiffness-proportional damping");
    c.geostatic =
        s.choice("start", {"rest", "geostatic"}, "rest",
                 "FE start: rest (stress-free, it settles under gravity in the run) or geostatic "
                 "(static equilibrium under gravity solved first, docs/theory.md eq. 3.36; the run "
                 "starts from it at rest; sets with geostatic_only are then released)") ==
        "geostatic";
    c.geostatic_steps = static_cast<int>(
        s.integer("geostatic_steps", 1, Range::closed(1, 1000),
                  "load steps of the geostatic solve (gravity ramped; more for a plastic slope)"));
    s.finish();
  }
  // DEM region.
  c.particles =
      read_particles(root.child("particles", true, "the disks"), case_dir, ParticleSources{true});
  c.contact = read_contact(root.child("contact", true, "disk-disk contact law"));
  {
    Section s = root.child("dem", false, "DEM settings");
    if (s.has("skin") || s.describing())
      c.skin = s.real("skin", 1e-4, Range::positive(), "m", "Verlet skin", "0.2 mean radius");
    c.local_damping = s.real("local_damping", 0.0, Range::half_open(0, 1), "",
                             "Cundall local damping alpha of the disks");
    c.bond = s.boolean("bond", false,
                       "bond every touching disk pair at the start (needs contact bond strengths)");
    c.bond_gap =
        s.real("bond_gap_tolerance", 0.01, Range::non_negative(), "",
               "disk pairs whose gap is below this fraction of the smaller radius get bonded");
    s.finish();
  }
  // Coupling.
  {
    Section s = root.child("coupling", true, "the FE-DEM interface (docs/theory.md §4)");
    c.interface_set =
        s.text("interface", "", "edge set of the mesh the disks may touch; empty: every free edge");
    c.substeps = static_cast<int>(
        s.integer("substeps", 1, Range::closed(1, 10000), "DEM steps per FE step"));
    c.edge_law = read_contact(
        s.child("contact", true,
                "disk-edge contact law (own kn, kt, mu, damping, rolling, bond strengths)"));
    c.bond_interface = s.boolean("bond", false,
                                 "bond every disk touching an interface edge at the start (needs "
                                 "coupling.contact bond strengths)");
    c.bond_interface_gap =
        s.real("bond_gap_tolerance", 0.01, Range::non_negative(), "",
               "disk-edge gaps below this fraction of the disk radius get bonded");
    s.finish();
  }
  read_landslide_sections(root, c.landslide);
  {
    Section s = root.child("time", true, "run length");
    c.t_end = s.real("t_end", std::nullopt, Range::positive(), "s", "end time");
    c.landslide.stop_kinetic_fraction = s.real(
        "stop_kinetic_fraction", 0.0, Range::half_open(0, 1), "",
        "after the settle stage, stop once the kinetic energy (FE + DEM) falls below this "
        "fraction of its peak, the motion having started (peak > 100 x the kinetic energy at "
        "the end of the settle stage); 0: run to t_end");
    s.finish();
  }
  {
    Section s = root.child("output", false, "what to write");
    c.every = s.integer("every", 100, Range::closed(1, 1e12),
                        "FE steps between field + particle snapshots (and the last)");
    c.series_every =
        s.integer("series_every", 10, Range::closed(1, 1e12),
                  "FE steps between rows of /series (each row also checks for blow-up)");
    c.blowup_fraction = s.real(
        "blowup_fraction", 0.25, Range{0.0, 1.0, true, false}, "",
        "the run fails when |energy balance error| exceeds this fraction of the energy in play");
    c.checkpoint_every =
        s.integer("checkpoint_every", 0, Range::at_least(0),
                  "FE steps between checkpoints (checkpoint.h5 in the output folder, for fdem run "
                  "--restart; 0: none; SIGTERM and Ctrl-C write one too)");
    c.probes = read_probes(s);
    s.finish();
  }
  root.finish();
  if (!root.describing()) {
    if (c.bond && !has_bond_strengths(c.contact))
      throw InputError(root.file() +
                       ": $.dem.bond: bonds need contact.bond_normal_strength and "
                       "bond_shear_strength > 0 (a bond of zero strength breaks at once)");
    if (c.bond_interface && !has_bond_strengths(c.edge_law))
      throw InputError(root.file() +
                       ": $.coupling.bond: bonds need coupling.contact.bond_normal_strength and "
                       "bond_shear_strength > 0 (a bond of zero strength breaks at once)");
    bool released = false;
    for (const auto& b : c.boundary) released = released || b.geostatic_only;
    if (released && !c.geostatic)
      throw InputError(root.file() +
                       ": $.boundary: a set with geostatic_only needs explicit.start = "
                       "\"geostatic\" (its reaction comes from the geostatic solve)");
    if (!c.landslide.seismic_set.empty()) {
      bool absorbing = false;
      for (const auto& b : c.boundary)
        absorbing = absorbing || (b.type == "absorbing" && b.set == c.landslide.seismic_set);
      if (!absorbing)
        throw InputError(root.file() + ": $.trigger.seismic_set: \"" + c.landslide.seismic_set +
                         "\" is not an absorbing set of $.boundary (the record enters through "
                         "the dashpots of { \"type\": \"absorbing\", \"set\": ... })");
    }
    if (c.landslide.settle.bond && !has_bond_strengths(c.contact))
      throw InputError(root.file() +
                       ": $.settle.bond: bonds need contact.bond_normal_strength and "
                       "bond_shear_strength > 0 (a bond of zero strength breaks at once)");
  }
  return c;
}

// One row of /series: time, every energy term of the coupled ledger, bonds, probes.
void write_series(coupling::SurfaceOutput& out, const coupling::SurfaceCoupling& cp,
                  const fem::ExplicitSolver& fe, const dem::DemSystem& dem,
                  const std::vector<Probe>& probes) {
  const auto e = cp.energies();
  const std::pair<const char*, double> row[] = {
      {"time", cp.time()},
      {"step", static_cast<double>(cp.steps())},
      {"fe_kinetic", e.fe.kinetic},
      {"fe_strain", e.fe.internal},
      {"fe_damping", e.fe.damping},
      {"fe_external", e.fe.external},
      {"dem_kinetic", e.dem.kinetic},
      {"dem_elastic", e.dem.elastic},
      {"dem_work_gravity", e.dem.work_gravity},
      {"dem_work_walls", e.dem.work_walls},
      {"dem_dissipated_friction", e.dem.dissipated_friction},
      {"dem_dissipated_viscous", e.dem.dissipated_viscous},
      {"dem_dissipated_local_damping", e.dem.dissipated_local_damping},
      {"dem_dissipated_rolling", e.dem.dissipated_rolling},
      {"dem_dissipated_bonds", e.dem.dissipated_bonds},
      {"interface_elastic", e.interface_elastic},
      {"interface_dissipated", e.interface_dissipated},
      {"interface_work_on_fe", e.interface_work_on_fe},
      {"stored", e.stored()},
      {"dissipated", e.dissipated()},
      {"work_in", e.work_in()},
      {"initial", e.initial},
      {"balance_error", e.balance_error()},
      {"bonds", static_cast<double>(dem.bonded_count())},
      {"broken_bonds", static_cast<double>(dem.broken_bonds())},
      {"interface_bonds", static_cast<double>(cp.bonded_count())},
      {"interface_broken_bonds", static_cast<double>(cp.broken_bonds())},
      {"interface_fx", cp.force_on_disks().x()},
      {"interface_fy", cp.force_on_disks().y()},
  };
  for (const auto& [name, v] : row) out.series(name, v);
  write_probes(out, probes, fe.displacement(), fe.internal_force());
}

// Energy in play: the largest of the stored, dissipated and supplied energy so far.
double energy_in_play(const coupling::CoupledEnergies& e) {
  return std::max({e.initial, e.stored(), e.dissipated(), std::abs(e.work_in())});
}

// A run that blows up stops with a diagnostic (the output written so far stays valid).
void check_health(const coupling::SurfaceCoupling& cp, const fem::ExplicitSolver& fe, double scale,
                  double fraction) {
  const auto e = cp.energies();
  if (!fe.finite() || !std::isfinite(e.stored()) || !std::isfinite(e.balance_error()))
    throw RunError("non-finite state at FE step " + std::to_string(cp.steps()) +
                   " (t = " + core::fmt(cp.time()) +
                   " s): the run blew up; lower explicit.dt or raise coupling.substeps, or check "
                   "the stiffnesses");
  const double err = std::abs(e.balance_error());
  if (err > fraction * std::max(scale, 1e-300))
    throw RunError("energy balance error " + core::fmt(err) + " J/m is " + core::fmt(err / scale) +
                   " of the energy in play (" + core::fmt(scale) + " J/m) at FE step " +
                   std::to_string(cp.steps()) + " (t = " + core::fmt(cp.time()) +
                   " s), above output.blowup_fraction = " + core::fmt(fraction) +
                   ": energy grows, the run is unstable");
}

// The geostatic state of the FE region (explicit.start = geostatic), or none.
std::unique_ptr<fem::GeostaticState> geostatic_start(const SurfaceCase& c, const fem::FeModel& m,
                                                     const std::string& path) {
  if (!c.geostatic) return nullptr;
  const fem::Loads held = build_loads(c.boundary, c.gravity, m.mesh(), GeostaticUse::Static);
  auto g = std::make_unique<fem::GeostaticState>(fem::solve_geostatic(m, held, c.geostatic_steps));
  std::fprintf(stderr,
               "[%s] geostatic start: %d load step(s), %d linear solve(s), relative residual "
               "%.3g\n",
               fs::path(path).parent_path().filename().string().c_str(), g->steps, g->iterations,
               g->residual);
  return g;
}

// The loads of the run: the released sets' geostatic reactions, the seismic ground motion.
fem::Loads run_loads(const SurfaceCase& c, const fem::FeModel& m, const fem::GeostaticState* g,
                     const std::string& path) {
  fem::Loads l =
      build_loads(c.boundary, c.gravity, m.mesh(), g ? GeostaticUse::Run : GeostaticUse::Refuse);
  if (g) {
    const fem::Loads held = build_loads(c.boundary, c.gravity, m.mesh(), GeostaticUse::Static);
    l.nodal_forces.push_back(
        fem::released_reactions(*g, fem::AssembledLoads(m, held), fem::AssembledLoads(m, l)));
  }
  if (!c.landslide.seismic_set.empty())
    l.ground.push_back(seismic_ground_motion(
        c.landslide,
        fem::edge_set(m.mesh(), c.landslide.seismic_set, path + ": $.trigger.seismic_set")));
  return l;
}

void write_surface_checkpoint(const RunOptions& opts, coupling::SurfaceOutput& out,
                              const fem::ExplicitSolver& fe, const dem::DemSystem& dem,
                              const coupling::SurfaceCoupling& cp, double scale,
                              const LandslideStages* slide) {
  core::write_run_checkpoint(opts.out_dir, "surface", cp.steps(), out.file(), out.xdmf_steps(),
                             [&](core::H5File& f) {
                               f.attribute("/checkpoint/run", "energy_scale", scale);
                               fem::write_explicit_state(f, "/checkpoint/fem", fe);
                               dem::write_system_state(f, "/checkpoint/dem", dem);
                               coupling::write_coupling_state(f, "/checkpoint/coupling", cp);
                               if (slide) slide->write_state(f, "/checkpoint/landslide");
                             });
}

// Restores the three parts (built and prepared from the case) from a checkpoint that
// open_run_checkpoint accepted; returns the energy scale of the blow-up check.
double read_surface_checkpoint(const core::H5File& f, fem::ExplicitSolver& fe, dem::DemSystem& dem,
                               coupling::SurfaceCoupling& cp, const fem::FeModel& model,
                               const std::string& where) {
  const auto n = fem::stored_explicit_size(f, "/checkpoint/fem");
  const std::size_t disks = dem::stored_particle_count(f, "/checkpoint/dem");
  if (n.dofs != static_cast<std::size_t>(model.n_dofs()) ||
      n.points != static_cast<std::size_t>(model.n_points()) || disks != dem.particles.size())
    throw InputError(where + ": " + f.path() + ": a checkpoint of a mesh of " +
                     std::to_string(n.dofs) + " dofs and " + std::to_string(n.points) +
                     " Gauss points and " + std::to_string(disks) + " disks; the case has " +
                     std::to_string(model.n_dofs()) + " dofs, " + std::to_string(model.n_points()) +
                     " Gauss points and " + std::to_string(dem.particles.size()) + " disks");
  try {
    fem::read_explicit_state(f, "/checkpoint/fem", fe);
    dem::read_system_state(f, "/checkpoint/dem", dem);
    coupling::read_coupling_state(f, "/checkpoint/coupling", cp);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  return f.read_double_attribute("/checkpoint/run", "energy_scale");
}

// The landslide stages of a checkpoint (written by a run of the same case).
void restore_landslide(const core::H5File& f, LandslideStages& slide, const std::string& where) {
  if (!f.exists("/checkpoint/landslide/scalars"))
    throw InputError(where + ": " + f.path() +
                     ": the checkpoint has no landslide stages (written by a case without "
                     "settle, trigger or runout sections)");
  try {
    slide.restore(f, "/checkpoint/landslide");
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

}  // namespace

std::string describe_surface_case() {
  std::vector<core::ParamDoc> docs;
  Section s = Section::describing(&docs);
  read_case(s, ".");
  return "A case file with a \"coupling\" section is a surface-coupled FE + DEM run "
         "(docs/theory.md §4).\n\n" +
         core::docs_markdown(docs);
}

void check_surface_case(const core::Json& root, const std::string& case_path) {
  const std::string case_dir = fs::path(case_path).parent_path().string();
  Section sec(root, case_path);
  read_case(sec, case_dir.empty() ? "." : case_dir);
}

int run_surface_case(const core::Json& root, const RunOptions& opts) {
  const std::string where = "fdem run --restart";
  std::optional<core::H5File> checkpoint;  // checked before any work
  if (!opts.restart.empty()) checkpoint = core::open_run_checkpoint(opts.restart, "surface", where);
  const std::string& path = opts.case_path;
  const std::string case_dir = fs::path(path).parent_path().string();
  Section sec(root, path);
  const SurfaceCase c = read_case(sec, case_dir.empty() ? "." : case_dir);

  // FE region. Its own step is replaced by the coupled one (SurfaceCouplingOptions::dt).
  auto model = build_fe_model(c.mesh, c.materials, c.plane, path);
  const auto geo = geostatic_start(c, *model, path);
  const fem::Loads loads = run_loads(c, *model, geo.get(), path);
  const std::vector<Probe> probes = make_probes(c.probes, model->mesh());
  fem::ExplicitOptions eo;
  eo.check_dt = false;  // checked below against the coupled limit, naming $.explicit.dt
  eo.rayleigh_alpha = c.rayleigh_alpha;
  eo.rayleigh_beta = c.rayleigh_beta;
  fem::ExplicitSolver fe(*model, loads, eo);
  if (geo) fem::start_from_geostatic(*geo, fe);

  // DEM region.
  dem::DemSystem dem;
  BuiltParticles built = build_particles(c.particles, dem.particles);
  if (dem.particles.size() == 0) throw InputError(path + ": $.particles: no disk");
  if (built.from_file && built.file_boundary != dem::Boundary::Open)
    throw InputError(path + ": $.particles.file: " + c.particles.file +
                     " is a periodic packing; a coupled run has an open DEM region");
  dem.law = dem::ContactLaw(c.contact);
  dem.wall_law = dem.law;
  dem.gravity = c.gravity;
  dem.local_damping = c.local_damping;
  dem.track_energy = true;
  double rmean = 0;
  for (double r : dem.particles.r) rmean += r;
  rmean /= static_cast<double>(dem.particles.size());
  dem.skin = c.skin.value_or(0.2 * rmean);

  // Coupling. Its set-up errors name the case file and the field.
  auto edges =
      coupling::make_interface(model->mesh(), c.interface_set, path + ": $.coupling.interface");
  coupling::SurfaceCouplingOptions co;
  co.law = c.edge_law;
  co.substeps = c.substeps;
  co.dt = c.dt;
  co.safety = c.safety;
  std::unique_ptr<coupling::SurfaceCoupling> cp;
  try {
    cp = std::make_unique<coupling::SurfaceCoupling>(dem, fe, std::move(edges), co);
  } catch (const InputError& e) {
    throw InputError(path + ": $.coupling: " + e.what());
  }
  const double dem_limit = cp->dem_dt_limit(), fe_limit = cp->fe_dt_limit();
  if (fe.dt() > fe_limit)
    throw InputError(
        path + ": $.explicit.dt: " + core::fmt(fe.dt()) + " s is above the FE stable limit " +
        core::fmt(fe_limit) + " s (FE region " + core::fmt(fe.critical_dt()) +
        " s, stiffened by the disk-edge springs coupling.contact.kn = " + core::fmt(c.edge_law.kn) +
        " N/m); allowed range (0, " + core::fmt(fe_limit) + "] s");
  if (dem.dt > dem_limit)
    throw InputError(
        path + ": $.explicit.dt: the DEM step dt / coupling.substeps = " + core::fmt(fe.dt()) +
        " / " + std::to_string(c.substeps) + " = " + core::fmt(dem.dt) +
        " s is above the DEM stable limit " + core::fmt(dem_limit) +
        " s = 0.3 sqrt(m_min / k_max) (disk-disk and disk-edge springs); allowed "
        "range of explicit.dt (0, " +
        core::fmt(c.substeps * dem_limit) + "] s, or raise $.coupling.substeps");
  try {
    cp->prepare();
  } catch (const InputError& e) {
    throw InputError(path + ": $.particles." + c.particles.source + ": " + e.what());
  }
  check_initial_overlaps(dem, c.particles, path);
  if (!built.history.empty())
    dem::restore_pair_history(dem, built.history);  // packing file: bonds, springs
  if (c.bond) dem.bond_contacts(c.bond_gap);
  const std::int64_t edge_bonds = c.bond_interface ? cp->bond_interface(c.bond_interface_gap) : 0;

  const std::string label = fs::path(path).parent_path().filename().string();
  const auto nsteps = static_cast<std::int64_t>(std::ceil(c.t_end / fe.dt() - 1e-9));
  std::fprintf(
      stderr,
      "[%s] %s: %d %s elements, %zu disks, %zu interface edges; FE dt = %.4g s (limit %.4g s), "
      "DEM dt = %.4g s (limit %.4g s, %d substeps); %lld disk bonds, %lld disk-edge bonds; "
      "%lld FE steps, %d thread(s)\n",
      label.c_str(), c.title.c_str(), model->n_elements(), model->mesh().type_names().c_str(),
      dem.particles.size(), cp->interface().size(), fe.dt(), fe_limit, dem.dt, dem_limit,
      c.substeps, static_cast<long long>(dem.bonded_count()), static_cast<long long>(edge_bonds),
      static_cast<long long>(nsteps), omp_get_max_threads());

  std::optional<LandslideStages> slide;
  if (c.landslide.active())
    slide.emplace(c.landslide, dem, *cp, c.local_damping, fe.dt(), opts.out_dir, label);
  double scale = energy_in_play(cp->energies());
  if (checkpoint) {
    scale = read_surface_checkpoint(*checkpoint, fe, dem, *cp, *model, where);
    if (slide) restore_landslide(*checkpoint, *slide, where);
  }
  std::optional<coupling::SurfaceOutput> writer;
  if (checkpoint) {
    const core::OutputIndex index = core::read_output_index(*checkpoint);
    checkpoint.reset();
    core::restore_output(opts.restart, opts.out_dir, index);
    writer.emplace(opts.out_dir, *model, index.xdmf);
    std::fprintf(stderr, "[%s] restarted from %s at FE step %lld\n", label.c_str(),
                 opts.restart.c_str(), static_cast<long long>(cp->steps()));
  } else {
    writer.emplace(opts.out_dir, *model, path, opts.case_text, opts.threads);
  }
  coupling::SurfaceOutput& out = *writer;
  if (slide && opts.restart.empty()) slide->start(out.file());
  auto series_row = [&] {
    write_series(out, *cp, fe, dem, probes);
    if (slide) slide->series(out);
  };
  if (opts.restart.empty()) {
    out.file().attribute("/meta", "fe_dt", fe.dt());
    out.file().attribute("/meta", "dem_dt", dem.dt);
    out.file().attribute("/meta", "substeps", static_cast<std::int64_t>(c.substeps));
    out.file().attribute("/meta", "particles", static_cast<std::int64_t>(dem.particles.size()));
    out.file().attribute("/meta", "interface_edges",
                         static_cast<std::int64_t>(cp->interface().size()));
    series_row();
    out.snapshot(fe, dem, *cp);
  }

  core::Progress progress(label, nsteps, opts.progress);
  try {
    bool stop = false;
    for (std::int64_t n = cp->steps() + 1; n <= nsteps && !stop; ++n) {
      if (slide) slide->before_step();
      cp->step();
      if (slide) slide->after_step(out.file());
      bool s_out = n % c.series_every == 0 || n == nsteps;
      if (s_out && slide) stop = slide->stop_reached(out.file());
      const bool f_out = n % c.every == 0 || n == nsteps || stop;
      s_out = s_out || stop;
      if (s_out) {
        series_row();
        scale = std::max(scale, energy_in_play(cp->energies()));
        check_health(*cp, fe, scale, c.blowup_fraction);
      }
      if (f_out) out.snapshot(fe, dem, *cp);
      progress.update(n, cp->time());
      if (c.checkpoint_every > 0 && n % c.checkpoint_every == 0 && n < nsteps)
        write_surface_checkpoint(opts, out, fe, dem, *cp, scale, slide ? &*slide : nullptr);
      if (core::interrupted()) {
        // The checkpoint first: the outputs of the stop are not the uninterrupted run's.
        if (n < nsteps)
          write_surface_checkpoint(opts, out, fe, dem, *cp, scale, slide ? &*slide : nullptr);
        if (!s_out) series_row();
        if (!f_out) out.snapshot(fe, dem, *cp);
        out.status("interrupted");
        out.close();
        const std::string hint = n < nsteps && !slide
                                     ? "; fdem run " + opts.case_path + " --restart " +
                                           core::checkpoint_path(opts.out_dir) + " continues"
                                     : "";
        std::fprintf(stderr,
                     "[%s] interrupted at FE step %lld; output in %s is complete up to here%s\n",
                     label.c_str(), static_cast<long long>(n), opts.out_dir.c_str(), hint.c_str());
        return 130;
      }
    }
  } catch (const RunError&) {
    out.snapshot(fe, dem, *cp);  // the last state, for diagnosis
    out.status("failed");
    out.close();
    throw;
  }
  progress.finish(cp->steps(), cp->time());
  if (slide) slide->finish(out.file());
  const auto e = cp->energies();
  std::fprintf(
      stderr,
      "[%s] done: %s/run.h5 (+ run.xmf); energy balance error %.3g J/m of %.3g J/m in play; "
      "%lld disk bonds and %lld disk-edge bonds broken; coupling %.3g s detect + %.3g s "
      "interface\n",
      label.c_str(), opts.out_dir.c_str(), e.balance_error(), scale,
      static_cast<long long>(dem.broken_bonds()), static_cast<long long>(cp->broken_bonds()),
      cp->timers().detect, cp->timers().interface);
  out.status("completed");
  out.close();
  return 0;
}

}  // namespace fdem::cases
