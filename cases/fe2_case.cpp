// `fdem run` for FE² case files (docs/theory.md §6, §10): a case with a top-level "rve"
// section. Reads the FE sections (mesh, materials with "model": "rve", boundary) through
// cases/fe_sections and the "rve" and "output" sections into the options of the FE² library
// (coupling/fe2/), then sets the run up: the RVEs (rve_source.hpp: generated and cached in the
// output folder, a packing file, or a verification lattice), the RveMaterial, the FE model and
// its quasi-static Newton solver, a restart's state (fe2_restart.hpp); and runs it
// (fe2_run.hpp). The output: run.h5 + run.xmf and rve.h5 (fe2_output.hpp), checkpoints
// (fe2_checkpoint.hpp), the pure-DEM reference in /series/dem_* (dem_reference.hpp).
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>

#include "cases/case_checks.hpp"
#include "cases/fe_sections.hpp"
#include "cases/memory_checks.hpp"
#include "cases/run_options.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/mpi_context.hpp"
#include "coupling/fe2/fe2_restart.hpp"
#include "coupling/fe2/fe2_run.hpp"
#include "coupling/fe2/rve_material.hpp"
#include "coupling/fe2/rve_source.hpp"
#include "fem/newton_solver.hpp"

namespace fdem::cases {
namespace {
namespace fs = std::filesystem;
using core::Range;
using core::Section;
using namespace fdem::fem;

struct Fe2Spec {
  std::string title;
  MeshSpec mesh;
  std::vector<MaterialSpec> materials;
  std::vector<BoundarySpec> boundary;
  double t_end = 1;
  NewtonOptions newton;
  bool log_iterations = false;
  ControlSpec control;                 // static.control
  SecondGradientSpec second_gradient;  // static.second_gradient (macro model)
  fe2::SettleOptions settle;           // rve.settle
  // rve
  fe2::RveSourceOptions source;  // its file as written (relative to the case file)
  fe2::RveMaterialOptions rve;
  fe2::DemReferenceOptions ref;
  // output
  int every = 1, checkpoint_every = 0;
  std::vector<fe2::RvePoint> rve_points;
  std::string where_points;
  double balance_tolerance = 0.1;  // parallel.balance_tolerance (MPI ranks)
};

// The case-file names of the tangents, in the order of the choice.
constexpr std::pair<fe2::TangentKind, const char*> kTangents[] = {
    {fe2::TangentKind::Network, "network"},
    {fe2::TangentKind::Perturbation, "perturbation"},
    {fe2::TangentKind::Secant, "secant"}};
const char* tangent_name(fe2::TangentKind t) {
  for (const auto& [k, name] : kTangents)
    if (k == t) return name;
  return "?";
}

// rve.generate: the preparation of generated packings.
void read_generate(Section& r, Fe2Spec& c) {
  Section g = r.child(
      "generate", false,
      "generate: packing preparation (isotropic compaction with mu = 0, then friction and bonds)");
  auto& s = c.source.generate;
  s.nx = static_cast<int>(
      g.integer("nx", 20, Range::closed(2, 1000), "disks per lattice row of the initial gas"));
  s.ny = static_cast<int>(
      g.integer("ny", 20, Range::closed(2, 1000), "lattice rows of the initial gas"));
  s.radius_min =
      g.real("radius_min", 0.5e-3, Range::positive(), "m", "smallest radius (diameters uniform)");
  s.radius_max = g.real("radius_max", 1.0e-3, Range::positive(), "m", "largest radius");
  s.density = g.real("density", 2650, Range::positive(), "kg/m^3", "grain density");
  s.seed = static_cast<std::uint64_t>(g.integer("seed", 1, Range::closed(0, 1e15), "random seed"));
  c.source.packings =
      static_cast<int>(g.integer("packings", 1, Range::closed(1, 512),
                                 "independently prepared packings (seeds seed, seed + 1, ...), one "
                                 "drawn per Gauss point from rve.orientation_seed"));
  s.sigma0 = g.real("sigma0", 1e5, Range::positive(), "Pa", "isotropic compaction pressure");
  s.bonds = g.boolean("bonds", true, "bond every contact of the compacted packing");
  s.bond_gap = g.real("bond_gap", 1e-3, Range::non_negative(), "",
                      "pairs closer than this times the smaller radius are bonded");
  s.compaction_inertia = g.real("compaction_inertia", 1e-2, Range::half_open(1e-6, 1), "",
                                "inertia number of the servo's largest strain rate");
  s.stress_tolerance = g.real(
      "stress_tolerance", 1e-3, Range::positive(), "",
      "relative error of the cell stresses (sigma_xx, sigma_yy = -sigma0, sigma_xy = 0) to accept");
  if (!g.describing() && !(s.radius_max >= s.radius_min))
    g.fail("radius_max", "must be >= radius_min");
  g.finish();
}

// rve.lattice: the verification lattice.
void read_lattice(Section& r, Fe2Spec& c) {
  Section l = r.child("lattice", false, "lattice: bonded triangular lattice of equal disks");
  auto& lat = c.source.lattice;
  lat.nx = static_cast<int>(l.integer("nx", 6, Range::closed(2, 1000), "disks per row"));
  lat.ny = static_cast<int>(l.integer("ny", 6, Range::closed(2, 1000), "rows (even)"));
  lat.radius = l.real("radius", 1e-3, Range::positive(), "m", "disk radius");
  lat.density = l.real("density", 2650, Range::positive(), "kg/m^3", "grain density");
  if (!l.describing() && lat.ny % 2)
    l.fail("ny", "must be even (periodic rows of a triangular lattice)");
  l.finish();
}

// rve.contact: the contact law of the RVE.
void read_contact(Section& r, Fe2Spec& c) {
  Section k = r.child("contact", true, "disk-disk contact law of the RVE (docs/theory.md §2)");
  auto& p = c.rve.model.contact;
  p.kn = k.real("kn", std::nullopt, Range::positive(), "N/m",
                "normal stiffness (kappa = kn / sigma0)");
  p.kt = k.real("kt", std::nullopt, Range::non_negative(), "N/m", "tangential stiffness");
  p.mu = k.real("friction", 0.5, Range::non_negative(), "",
                "Coulomb friction of the test (0 during compaction)");
  p.bond_normal_strength = k.real("bond_normal_strength", 0.0, Range::non_negative(), "N/m",
                                  "bond tensile strength b_n");
  p.bond_shear_strength =
      k.real("bond_shear_strength", 0.0, Range::non_negative(), "N/m", "bond shear strength b_t");
  p.contact_cohesion = k.real(
      "contact_cohesion", 0.0, Range::non_negative(), "N/m",
      "f_c of every unbonded contact: f_n >= -f_c, |f_t| <= mu (f_n + f_c), re-formed on touching "
      "(0: off; switched on with the friction after compaction)");
  p.cohesion_reforms = k.boolean(
      "contact_cohesion_reforms", true,
      "true: every pair within f_c / k_n carries f_c (re-formed on touching); false: only "
      "the contacts of the compacted packing, each until it lets go (a bond that slides)");
  const double e = k.real("restitution", 1.0, Range::closed(0.01, 1), "",
                          "normal restitution (1: no viscous damping)");
  if (e < 1) {
    p.damping = dem::Damping::Restitution;
    p.restitution = e;
  }
  c.source.generate.friction = p.mu;
  k.finish();
}

// rve.dem: the DEM integration of the RVE.
void read_rve_dem(Section& r, Fe2Spec& c) {
  Section d = r.child("dem", false, "DEM integration of the RVE");
  c.source.dt_factor = d.real("dt_factor", 0.5, Range::closed(0.01, 1), "",
                              "time step as a fraction of the stable limit 0.3 sqrt(m_min/k)");
  c.source.skin_factor = d.real("skin", 0.4, Range::positive(), "", "neighbour skin in mean radii");
  c.rve.model.local_damping =
      d.real("local_damping", 0.5, Range::half_open(0, 1), "", "Cundall local damping alpha");
  c.source.prepare_tol = d.real("prepare_tol_unbalanced", 1e-4, Range::positive(), "",
                                "unbalanced force ratio of the prepared RVE");
  d.finish();
}

// rve.solve: the strain-driven RVE solve.
void read_solve(Section& r, Fe2Spec& c) {
  Section s = r.child("solve", false, "strain-driven RVE solve (docs/theory.md §6)");
  auto& o = c.rve.solve;
  o.max_inertia = s.real("max_inertia", 1e-3, Range::positive(), "",
                         "largest inertia number while the cell deforms");
  o.min_deform_steps = static_cast<int>(s.integer("min_deform_steps", 10, Range::closed(1, 1e7),
                                                  "fewest DEM steps of the deformation"));
  o.tol_unbalanced = s.real("tol_unbalanced", 1e-3, Range::positive(), "",
                            "unbalanced force ratio that ends the relaxation");
  o.check_interval = static_cast<int>(s.integer("check_interval", 20, Range::closed(1, 1e6),
                                                "relaxation steps between two checks"));
  o.max_relax_steps =
      s.integer("max_relax_steps", 20000, Range::closed(1, 1e10),
                "relaxation steps after which the RVE has failed (the step is cut)");
  o.accept_unbalanced =
      s.real("accept_unbalanced", 0.0, Range::half_open(0, 1), "",
             "fallback: an RVE above tol_unbalanced after max_relax_steps is accepted if its ratio "
             "is at most this (0: off, it has failed; the series rve_max_unbalanced shows it)");
  if (!s.describing() && o.accept_unbalanced > 0 && o.accept_unbalanced < o.tol_unbalanced)
    s.fail("accept_unbalanced", "must be 0 (off) or >= tol_unbalanced");
  o.p_floor = s.real("p_floor", 0.0, Range::non_negative(), "Pa",
                     "smallest pressure used in the inertia number");
  c.rve.iterate_tolerance = s.real(
      "iterate_tolerance", 0.0, Range::non_negative(), "",
      "unbalanced force ratio that ends the solves of Newton iterates; the converged iterate is "
      "confirmed at tol_unbalanced, continuing the relaxation (0: every solve at tol_unbalanced)");
  if (!s.describing() && c.rve.iterate_tolerance > 0 && c.rve.iterate_tolerance < o.tol_unbalanced)
    s.fail("iterate_tolerance", "must be 0 (off) or >= tol_unbalanced");
  const std::string warm = s.choice(
      "warm_start", {"off", "iterates", "path"}, "off",
      "an iterate's solve starts from the point's last iterate of the step when it continues it "
      "(no unloading): the converged iterate confirmed by a solve from the converged state "
      "(iterates), or kept once relaxed to tol_unbalanced (path)");
  using WS = fe2::RveMaterialOptions::WarmStart;
  c.rve.warm_start = warm == "path" ? WS::Path : warm == "iterates" ? WS::Iterates : WS::Off;
  // What a point remembers of its iterates does not move with its RVE between ranks yet.
  if (!s.describing() && core::mpi::size() > 1 &&
      (c.rve.iterate_tolerance > 0 || c.rve.warm_start != WS::Off))
    s.fail("iterate_tolerance", "loose iterates and warm starts run on one MPI rank only (got " +
                                    std::to_string(core::mpi::size()) + " ranks); set " +
                                    "iterate_tolerance 0 and warm_start off");
}

// rve.tangent and its parameters, rve.max_strain_increment.
void read_tangent(Section& r, Fe2Spec& c) {
  const std::string t =
      r.choice("tangent", {"network", "perturbation", "secant"}, "network",
               "contact-network elastic operator, perturbation tangent (3 extra solves), or the "
               "network operator with Broyden secant updates from the step's solves");
  for (const auto& [k, name] : kTangents)
    if (t == name) c.rve.tangent = k;
  c.rve.perturbation =
      r.real("perturbation", 1e-5, Range::positive(), "", "strain of each perturbation solve");
  c.rve.tangent_every_iteration =
      r.choice("tangent_update", {"iteration", "step"}, "iteration",
               "perturbation tangent at every iteration (full Newton) or once per load step "
               "(modified Newton)") == "iteration";
  c.rve.max_strain_increment =
      r.real("max_strain_increment", 0.02, Range::positive(), "",
             "largest |dH_ij| an RVE solve accepts (a larger Newton iterate cuts the step)");
}

// rve.settle: settle events when Newton stalls.
void read_settle(Section& r, Fe2Spec& c) {
  Section d = r.child(
      "settle", false,
      "when Newton stalls below dt_min: let metastable RVEs settle at their fixed cell and go on "
      "(RveMaterial::settle)");
  c.settle.max_events =
      static_cast<int>(d.integer("max_events", 0, Range::closed(0, 1e6),
                                 "settle events allowed in a run (0: a stall ends the run)"));
  c.settle.threshold = d.real("threshold", 0.01, Range::non_negative(), "",
                              "relative stress change that makes a settled RVE the converged one");
  d.finish();
}

// rve.shortcut: the linear shortcut of nearly elastic RVEs.
void read_shortcut(Section& r, Fe2Spec& c) {
  Section d = r.child(
      "shortcut", false,
      "linear shortcut of nearly elastic RVEs (RveMaterialOptions): later iterates of a step "
      "predicted from the prepared RVE's relaxed stiffness, the converged state solved for real");
  c.rve.shortcut_tolerance =
      d.real("tolerance", 0, Range::closed(0, 0.1), "",
             "largest |sigma - sigma_c - S eps| / |sigma_c| of a solve called linear (0: off)");
  c.rve.shortcut_reach =
      d.real("reach", 1.5, Range::closed(0, 10), "",
             "predictions for strain increments up to this multiple of the checked one");
  d.finish();
}

// rve.orientation: the image of the prepared RVE at each Gauss point.
void read_orientation(Section& r, Fe2Spec& c) {
  const std::string orientation = r.choice(
      "orientation", {"prepared", "random", "rotated"}, "prepared",
      "every Gauss point's RVE as prepared; one of the prepared RVE's 8 symmetric images (fabric "
      "turned by "
      "a multiple of 90 degrees or mirrored, the cell's sides on the axes) drawn per point from "
      "orientation_seed (random); or the RVE with its cell turned by one of orientation_angles "
      "angles "
      "(rotated: no direction special)");
  c.rve.random_orientation = orientation == "random";
  const auto angles =
      r.integer("orientation_angles", 16, Range::closed(2, 4096),
                "rotated: angles per packing, 2 pi (j + u) / n with a random offset u per packing");
  if (orientation == "rotated") c.rve.rotation_angles = static_cast<int>(angles);
  // The images (packings times angles) are indexed by 16 bits (RveMaterial).
  if (!r.describing() && orientation == "rotated" && c.source.packings * angles > 65535)
    r.fail("orientation_angles", "times generate.packings must be at most 65535 images");
  c.rve.orientation_seed = static_cast<std::uint64_t>(r.integer(
      "orientation_seed", 1, Range::closed(0, 1e15),
      "seed of the per-point draws of the image (orientation random or rotated) and of the packing "
      "(generate.packings)"));
}

// rve.dem_reference: the pure-DEM test of the same RVE.
void read_dem_reference(Section& r, Fe2Spec& c) {
  Section d = r.child("dem_reference", false,
                      "pure-DEM test of the same RVE under mixed control (L_yy imposed, sigma_xx "
                      "servo): /series/dem_*");
  c.ref.enabled = d.boolean("enabled", false, "run both references before the FE2 run");
  c.ref.axial_strain =
      d.real("axial_strain", 0.1, Range::positive(), "", "final axial compression strain");
  c.ref.lateral_stress = d.real("lateral_stress", -1e5, Range::any(), "Pa",
                                "servo target sigma_xx (tension positive)");
  c.ref.inertia =
      d.real("inertia", 1e-3, Range::positive(), "", "inertia number of the axial strain rate");
  c.ref.samples =
      static_cast<int>(d.integer("samples", 200, Range::closed(2, 1e6), "points of the curve"));
  c.ref.increment =
      d.real("increment", 1e-3, Range{0.0, 0.05, true, false}, "",
             "axial strain per increment of the incremental reference (/series/dem_inc_*)");
  c.ref.stress_tol = d.real(
      "stress_tol", 3e-3, Range{0.0, 0.1, true, false}, "",
      "relative sigma_xx error that, with the RVE's unbalanced force tolerance, ends an increment");
  d.finish();
}

void read_rve(Section& root, Fe2Spec& c) {
  Section r = root.child("rve", true, "the RVE of every Gauss point (docs/theory.md §6)");
  const std::string source =
      r.choice("source", {"generate", "file", "lattice"}, "generate",
               "generate a polydisperse packing (cached in the output folder), read a periodic "
               "packing file, or a bonded hexagonal lattice of equal disks (verification)");
  c.source.kind = source == "file"      ? fe2::RveSourceKind::File
                  : source == "lattice" ? fe2::RveSourceKind::Lattice
                                        : fe2::RveSourceKind::Generate;
  if (r.describing() || source == "file") {
    c.source.file =
        r.text("file", std::nullopt,
               "file: periodic packing (dem save_packing HDF5), relative to the case file");
    c.source.where_file = r.file() + ": " + r.key_path("file");
  }
  read_generate(r, c);
  read_lattice(r, c);
  read_contact(r, c);
  read_rve_dem(r, c);
  read_solve(r, c);
  read_tangent(r, c);
  read_settle(r, c);
  read_shortcut(r, c);
  read_orientation(r, c);
  c.rve.density =
      r.real("macro_density", 2000, Range::positive(), "kg/m^3", "macro density (reported only)");
  read_dem_reference(r, c);
  r.finish();
}

Fe2Spec read_case(Section& root, std::span<const MaterialModel> extra) {
  Fe2Spec c;
  c.title = root.text("title", "", "one-line description of the case");
  c.mesh = read_mesh_section(root);
  {
    Section a = root.child("analysis", false, "what to solve (FE2: quasi-static, plane strain)");
    c.t_end = a.real("t_end", 1.0, Range::positive(), "s", "final pseudo-time (load factor)");
    a.finish();
  }
  c.materials = read_materials_section(root, extra);
  c.boundary = read_boundary_section(root);
  read_rve(root, c);
  {
    NewtonOptions d;
    d.dt = 0.1;
    d.dt_min = 1e-4;
    d.dt_max = 0.0;
    d.max_iterations = 15;
    d.tol_residual = 1e-3;
    d.tol_displacement = 1e-3;
    c.newton =
        read_static_section(root, d, c.log_iterations, c.control,
                            " (an RVE stress carries its relaxation error)", &c.second_gradient);
    // The mixed element is Q8 only: refused here, before any RVE is prepared.
    if (c.second_gradient.enabled && c.mesh.generator != "gmsh" && c.mesh.element != "Q8")
      throw InputError(c.second_gradient.where +
                       ": the second-gradient model needs Q8 elements; "
                       "the mesh has " +
                       c.mesh.element);
  }
  {
    Section p = root.child("parallel", false,
                           "the RVEs over MPI ranks (mpirun -np N fdem run; docs/user_guide.md)");
    c.balance_tolerance = p.real(
        "balance_tolerance", 0.1, Range::closed(0, 100), "",
        "re-balance the RVEs between load steps when the busiest rank's RVE wall time of the "
        "step exceeds the mean by more than this fraction (0: at every step); results do not "
        "depend on it");
    p.finish();
  }
  {
    Section s = root.child("output", false, "what to write");
    c.every = static_cast<int>(s.integer("every", 1, Range::closed(1, 1e9),
                                         "write fields every this many steps (and the last)"));
    c.checkpoint_every =
        static_cast<int>(s.integer("checkpoint_every", 0, Range::closed(0, 1e9),
                                   "write checkpoint_<step>.h5 every this many steps (0: never)"));
    for (auto& p :
         s.children("rve_points", false, "Gauss points whose RVE snapshots go to rve.h5")) {
      fe2::RvePoint rp;
      rp.element = static_cast<int>(
          p.integer("element", std::nullopt, Range::closed(0, 1e9), "element index"));
      rp.point = static_cast<int>(
          p.integer("point", 0, Range::closed(0, 8), "Gauss point of the element"));
      c.where_points = p.file() + ": " + p.path();
      p.finish();
      c.rve_points.push_back(rp);
    }
    s.finish();
  }
  root.finish();
  return c;
}

// The RVEs of the case and the material made of them; logs what they are.
std::shared_ptr<fe2::RveMaterial> make_material(
    Fe2Spec& c, const RunOptions& opts, const std::function<void(const std::string&)>& log) {
  if (c.source.kind != fe2::RveSourceKind::Generate && c.source.packings > 1)
    throw InputError(opts.case_path +
                     ": $.rve.generate.packings: several packings need \"source\": \"generate\"");
  fs::create_directories(opts.out_dir);
  fe2::RveSourceOptions source = c.source;
  const fs::path case_dir = fs::path(opts.case_path).parent_path();
  if (source.kind == fe2::RveSourceKind::File && !fs::path(source.file).is_absolute())
    source.file = (case_dir / source.file).string();
  fe2::RveModel& rm = c.rve.model;
  // Over MPI ranks, rank 0 prepares (and caches) the RVEs first, the others then read them.
  std::vector<fe2::RveSnapshot> snaps;
  core::mpi::root_first([&] {
    snaps = fe2::prepare_rves(source, rm, opts.out_dir, opts.case_path + ": $.rve", log);
  });
  const fe2::RveSnapshot& snap = snaps.front();
  auto mat = std::make_shared<fe2::RveMaterial>(snaps, c.rve);
  const Mat2 s0 = mat->initial_stress();
  const double d = fe2::mean_diameter(snap.particles);
  const double p0 = -0.5 * s0.trace();
  std::ostringstream m;
  m << "RVE: " << snap.particles.size() << " disks, mean diameter " << core::fmt(d)
    << " m, stress (" << core::fmt(s0(0, 0)) << ", " << core::fmt(s0(1, 1)) << ", "
    << core::fmt(s0(0, 1)) << ") Pa, " << mat->initial_bonds() << " bonds, dt " << core::fmt(rm.dt)
    << " s";
  if (p0 > 0) m << ", kappa = kn/p0 = " << core::fmt(rm.contact.kn / p0);
  if (snaps.size() > 1) m << "; " << snaps.size() << " packings, one drawn per Gauss point";
  log(m.str());
  const Mat3 D = mat->mean_initial_tangent();
  log(std::string("RVE initial tangent, mean over the packings and images (") +
      tangent_name(c.rve.tangent) + ", Voigt): D11 " + core::fmt(D(0, 0)) + " D12 " +
      core::fmt(D(0, 1)) + " D22 " + core::fmt(D(1, 1)) + " D33 " + core::fmt(D(2, 2)) + " Pa");
  return mat;
}

void check_rve_points(const Fe2Spec& c, const FeModel& model) {
  for (const auto& rp : c.rve_points)
    if (rp.element >= model.n_elements() || rp.point >= model.ngp(rp.element))
      throw InputError(
          c.where_points + ": Gauss point (" + std::to_string(rp.element) + ", " +
          std::to_string(rp.point) + ") does not exist (elements 0.." +
          std::to_string(model.n_elements() - 1) + ", points 0.." +
          std::to_string(
              (rp.element < model.n_elements() ? model.ngp(rp.element) : model.max_ngp()) - 1) +
          ")");
}

// A restart's checkpoint is checked against the case's mesh before any work (preparing the
// RVEs can take minutes); restart_from reads its bulk once the model is set up.
void check_restart_file(const Fe2Spec& c, const RunOptions& opts) {
  const Mesh mesh = build_mesh(c.mesh, opts.case_path);
  fe2::check_checkpoint(opts.restart, 2 * static_cast<std::size_t>(mesh.n_nodes()),
                        static_cast<std::size_t>(count_points(mesh, mesh_integration(c.mesh))),
                        opts.case_path + ": --restart");
}

fe2::Fe2RunOptions run_options(const Fe2Spec& c, const RunOptions& opts, const std::string& label) {
  fe2::Fe2RunOptions o;
  o.out_dir = opts.out_dir;
  o.case_path = opts.case_path;
  o.case_text = opts.case_text;
  o.restart = opts.restart;
  o.label = label;
  o.progress = opts.progress;
  o.every = c.every;
  o.checkpoint_every = c.checkpoint_every;
  o.rve_points = c.rve_points;
  o.settle = c.settle;
  o.dem_reference = c.ref;
  o.balance_tolerance = c.balance_tolerance;
  return o;
}

using RveHolder = std::shared_ptr<std::shared_ptr<fe2::RveMaterial>>;

// Reads the case and checks that exactly one material is an RVE. The material of "model":
// "rve" is made after the case is read (it needs the output folder and the whole rve
// section): its maker hands out the holder's material.
Fe2Spec read_checked_case(const core::Json& root, const std::string& case_path,
                          const RveHolder& holder) {
  int n_rve_materials = 0;
  const MaterialModel rve_model{"rve", [holder, &n_rve_materials](Section&) -> MaterialMaker {
                                  ++n_rve_materials;
                                  return [holder]() -> std::shared_ptr<const Material> {
                                    return *holder;
                                  };
                                }};
  Section sec(root, case_path);
  Fe2Spec c = read_case(sec, std::span<const MaterialModel>(&rve_model, 1));
  if (n_rve_materials != 1)
    throw InputError(
        case_path +
        ": $.materials: an FE2 case needs exactly one material with \"model\": \"rve\" (found " +
        std::to_string(n_rve_materials) + ")");
  return c;
}

}  // namespace

void check_fe2_case(const core::Json& root, const std::string& case_path) {
  read_checked_case(root, case_path, std::make_shared<std::shared_ptr<fe2::RveMaterial>>());
}

int run_fe2_case(const core::Json& root, const RunOptions& opts) {
  const auto started = std::chrono::steady_clock::now();
  auto holder = std::make_shared<std::shared_ptr<fe2::RveMaterial>>();
  Fe2Spec c = read_checked_case(root, opts.case_path, holder);
  if (!opts.restart.empty()) check_restart_file(c, opts);
  const std::string label = fs::path(opts.case_path).parent_path().filename().string();
  const std::function<void(const std::string&)> log = [&](const std::string& m) {
    if (opts.progress) std::fprintf(stderr, "[%s] %s\n", label.c_str(), m.c_str());
  };

  // --- set-up: the material, the FE model and its solver, a restart's state ---
  check_rve_memory(c.mesh, c.source, opts.case_path);  // before the RVEs are prepared
  const auto mat = make_material(c, opts, log);
  *holder = mat;
  auto model = build_fe_model(c.mesh, c.materials, "strain", opts.case_path);
  const Loads loads = build_loads(c.boundary, Vec2(0, 0), model->mesh());
  check_rve_points(c, *model);
  NewtonOptions no = c.newton;
  no.t_end = c.t_end;
  apply_control(c.control, model->mesh(), no);
  const auto second_gradient = make_second_gradient(c.second_gradient, *model);
  NewtonSolver solver(*model, loads, no, second_gradient.get());
  if (c.log_iterations && core::mpi::root())
    solver.log = [](const std::string& m) { std::fprintf(stderr, "  %s\n", m.c_str()); };
  mat->attach(*model, solver.initial_states());
  fe2::CheckpointCounters from;
  if (!opts.restart.empty())
    from = fe2::restart_from(opts.restart, solver, *mat, opts.case_path + ": --restart", log);
  if (core::mpi::root())
    std::fprintf(
        stderr, "[%s] %s: %d %s elements, %d Gauss points (RVEs), %s tangent, %d thread(s)%s\n",
        label.c_str(), c.title.c_str(), model->n_elements(), model->mesh().type_names().c_str(),
        model->n_points(), tangent_name(c.rve.tangent), omp_get_max_threads(),
        core::mpi::size() > 1 ? (" x " + std::to_string(core::mpi::size()) + " MPI ranks").c_str()
                              : "");

  // --- solve and output ---
  fe2::Fe2RunOptions ro = run_options(c, opts, label);
  ro.started = started;
  return fe2::run_fe2(solver, *mat, no, from, ro);
}

std::string describe_fe2_case() {
  std::vector<core::ParamDoc> docs;
  Section s = Section::describing(&docs);
  const MaterialModel rve_model{"rve", [](Section&) -> MaterialMaker { return {}; }};
  read_case(s, std::span<const MaterialModel>(&rve_model, 1));
  return "A case file with an \"rve\" section is an FE2 multiscale run (docs/theory.md §6): the "
         "material "
         "with \"model\": \"rve\" is a periodic DEM RVE at every Gauss point.\n\n" +
         core::docs_markdown(docs);
}

}  // namespace fdem::cases
