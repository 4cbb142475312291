// `fdem run` for pure-FE case files (docs/theory.md §3, §10): reads the case (every key
// declared once through core::Section), builds mesh, materials and loads, runs the
// quasi-static Newton solver or the explicit solver, writes run.h5 + run.xmf.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "cases/case_checks.hpp"
#include "cases/fe_sections.hpp"
#include "cases/run_options.hpp"
#include "cases/strength_reduction_case.hpp"
#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "core/progress.hpp"
#include "core/run_checkpoint.hpp"
#include "fem/explicit_checkpoint.hpp"
#include "fem/explicit_solver.hpp"
#include "fem/fe_output.hpp"
#include "fem/gmsh_reader.hpp"
#include "fem/linear_elastic.hpp"
#include "fem/mesh_generators.hpp"
#include "fem/mohr_coulomb.hpp"
#include "fem/newton_checkpoint.hpp"
#include "fem/newton_solver.hpp"

namespace fdem::cases {
namespace {
namespace fs = std::filesystem;
using core::Range;
using core::Section;
using namespace fdem::fem;

struct CaseSpec {
  std::string title;
  MeshSpec mesh;
  std::vector<MaterialSpec> materials;
  std::vector<BoundarySpec> boundary;
  std::string type, plane;
  Vec2 gravity{0, 0};
  bool gravity_follows_load = false;  // static: gravity scaled by the load factor t
  double t_end = 1;
  NewtonOptions newton;
  ExplicitOptions expl;
  int every = 1, series_every = 1;
  long long checkpoint_every = 0;  // explicit: time steps; static: load steps
  std::vector<ProbeSpec> probes;
  bool log_iterations = false;
  ControlSpec control;                 // static.control
  SecondGradientSpec second_gradient;  // static.second_gradient
  StrengthReductionOptions srm;
};

CaseSpec read_case(Section& root) {
  CaseSpec c;
  c.title = root.text("title", "", "one-line description of the case");
  c.mesh = read_mesh_section(root);
  c.plane = "strain";
  {
    Section a = root.child("analysis", true, "what to solve");
    c.type = a.choice("type", {"static", "explicit", "strength_reduction"}, std::nullopt,
                      "static: quasi-static Newton in pseudo-time; explicit: central-difference "
                      "dynamics; strength_reduction: factor of safety of Mohr-Coulomb materials "
                      "(static trials under gravity ramped over the load steps)");
    c.plane = a.choice("plane", {"strain", "stress"}, "strain",
                       "plane strain or plane stress (elastic only)");
    c.gravity = a.vec2(
        "gravity", Vec2(0, 0), Range::any(), "m/s^2",
        "body force per unit mass; constant in time: static analyses apply it in full from "
        "the first load step (a load step that leaves it unchanged converges at once) unless "
        "gravity_follows_load");
    c.gravity_follows_load = a.boolean("gravity_follows_load", false,
                                       "static only: scale gravity by the load factor t (g t, in "
                                       "full at t = 1, like a ramp of the boundary "
                                       "loads); false: the full gravity at every load factor");
    if (c.gravity_follows_load && c.type == "explicit")
      a.fail("gravity_follows_load",
             "only a static analysis has a load factor (explicit: gravity is constant in time)");
    c.t_end = a.real("t_end", 1.0, Range::positive(), "s", "end time (static: final load factor)");
    a.finish();
  }
  c.materials = read_materials_section(root);
  c.boundary = read_boundary_section(root);
  {
    NewtonOptions d;
    d.dt = 0.1;
    d.dt_min = 1e-5;
    d.dt_max = 0.0;
    d.max_iterations = 25;
    d.tol_residual = 1e-8;
    d.tol_displacement = 1e-8;
    c.newton = read_static_section(root, d, c.log_iterations, c.control, "", &c.second_gradient);
    if (c.second_gradient.enabled && c.type != "static")
      throw InputError(c.second_gradient.where +
                       ": the second-gradient model is offered for static analyses only (this "
                       "case is " +
                       c.type + ")");
  }
  c.srm = read_strength_reduction_section(root);
  {
    Section s = root.child("explicit", false, "explicit central-difference settings");
    auto& o = c.expl;
    o.dt = s.real("dt", 0.0, Range::non_negative(), "s",
                  "time step; 0 = safety x stable limit; larger than the limit is refused");
    o.safety = s.real("safety", 0.9, Range::half_open(0.01, 1.0 + 1e-12), "",
                      "fraction of the stable step when dt = 0");
    o.rayleigh_alpha =
        s.real("rayleigh_alpha", 0.0, Range::non_negative(), "1/s", "mass-proportional damping");
    o.rayleigh_beta =
        s.real("rayleigh_beta", 0.0, Range::non_negative(), "s", "stiffness-proportional damping");
    s.finish();
  }
  {
    Section s = root.child("output", false, "what to write");
    c.every = static_cast<int>(s.integer("every", 1, Range::closed(1, 1e9),
                                         "write fields every this many steps (and the last)"));
    c.series_every =
        static_cast<int>(s.integer("series_every", 1, Range::closed(1, 1e9),
                                   "explicit: append to /series every this many steps"));
    c.checkpoint_every = s.integer(
        "checkpoint_every", 0, Range::at_least(0),
        "steps between checkpoints (explicit: time steps; static: accepted load steps; "
        "checkpoint.h5 in the output folder, for fdem run --restart; 0: none; SIGTERM and "
        "Ctrl-C write one too)");
    if (c.checkpoint_every > 0 && c.type == "strength_reduction")
      s.fail("checkpoint_every",
             "strength_reduction runs write no checkpoints (explicit and static analyses do)");
    if (c.checkpoint_every > 0 && c.second_gradient.enabled)
      s.fail("checkpoint_every",
             "runs with static.second_gradient write no checkpoints yet (the relaxed gradient "
             "and its multipliers are not saved); 0 is allowed");
    c.probes = read_probes(s);
    s.finish();
  }
  root.finish();
  return c;
}

// What the message of an interrupted run adds when it wrote a checkpoint at the stop.
std::string restart_hint(const RunOptions& opts, bool checkpoint_written) {
  if (!checkpoint_written) return "";
  return "; fdem run " + opts.case_path + " --restart " + core::checkpoint_path(opts.out_dir) +
         " continues";
}

std::unique_ptr<NewtonSolver> make_newton(const CaseSpec& c, const FeModel& model,
                                          const Loads& loads, const SecondGradient* sg) {
  NewtonOptions o = c.newton;
  o.t_end = c.t_end;
  apply_control(c.control, model.mesh(), o);
  auto s = std::make_unique<NewtonSolver>(model, loads, o, sg);
  if (c.log_iterations)
    s->log = [](const std::string& m) { std::fprintf(stderr, "  %s\n", m.c_str()); };
  return s;
}

void write_static_checkpoint(const RunOptions& opts, FeOutput& out, const NewtonSolver& s,
                             long long step) {
  core::write_run_checkpoint(
      opts.out_dir, "fem", step, out.file(), out.xdmf_steps(),
      [&](core::H5File& f) { write_newton_state(f, "/checkpoint/newton", s, step); });
}

// `step`: the load steps accepted before (a restart: those of the checkpoint). `sg`: the
// second-gradient model, whose fields are written too (no checkpoints: read_case refuses them).
int run_static(const CaseSpec& c, NewtonSolver& s, const SecondGradient* sg, long long step,
               const std::vector<Probe>& probes, FeOutput& out, const RunOptions& opts,
               const std::string& label) {
  core::Progress progress(label, 0, opts.progress);
  auto fields = [&] {
    if (sg) out.write_second_gradient(*sg, s.unknowns());
    out.write_fields(s.time(), s.displacement(), {}, s.states());
  };
  auto record = [&](const NewtonStepReport& r) {
    out.series("time", s.time());
    write_step_report(out, r);
    write_probes(out, probes, s.displacement(), s.internal_force());
  };
  if (opts.restart.empty()) {
    record(NewtonStepReport{});
    fields();
  }
  try {
    while (!s.finished()) {
      const auto r = s.step();
      ++step;
      record(r);
      if (opts.progress)
        std::fprintf(stderr, "[%s] step %lld t=%.6g dt=%.3g: %d iterations%s\n", label.c_str(),
                     step, r.t, r.dt, r.iterations,
                     r.cuts ? (", " + std::to_string(r.cuts) + " cuts").c_str() : "");
      if (step % c.every == 0 || s.finished()) fields();
      if (c.checkpoint_every > 0 && step % c.checkpoint_every == 0 && !s.finished())
        write_static_checkpoint(opts, out, s, step);
      if (core::interrupted()) {
        // The checkpoint first: the outputs of the stop are not the uninterrupted run's.
        const bool checkpoint = !s.finished() && !sg;
        if (checkpoint) write_static_checkpoint(opts, out, s, step);
        fields();
        out.status("interrupted");
        out.close();
        std::fprintf(stderr, "[%s] interrupted at t=%g; output in %s is complete up to here%s\n",
                     label.c_str(), s.time(), opts.out_dir.c_str(),
                     restart_hint(opts, checkpoint).c_str());
        return 130;
      }
    }
  } catch (const RunError&) {
    fields();
    out.status("failed");
    out.close();
    throw;
  }
  progress.finish(step, s.time());
  return 0;
}

void write_explicit_checkpoint(const RunOptions& opts, FeOutput& out, const ExplicitSolver& s) {
  core::write_run_checkpoint(
      opts.out_dir, "fem", s.step_count(), out.file(), out.xdmf_steps(),
      [&](core::H5File& f) { write_explicit_state(f, "/checkpoint/fem", s); });
}

int run_explicit(const CaseSpec& c, ExplicitSolver& s, const std::vector<Probe>& probes,
                 FeOutput& out, const RunOptions& opts, const std::string& label) {
  const auto nsteps = static_cast<long long>(std::ceil(c.t_end / s.dt() - 1e-9));
  std::fprintf(stderr, "[%s] explicit: dt=%.4g s (stable limit %.4g s), %lld steps\n",
               label.c_str(), s.dt(), s.critical_dt(), nsteps);
  const bool restarted = !opts.restart.empty();
  if (!restarted) {
    out.series("dt", s.dt());
    out.series("dt_critical", s.critical_dt());
  }
  core::Progress progress(label, nsteps, opts.progress);
  auto record = [&]() {
    const auto& e = s.energies();
    out.series("time", s.time());
    out.series("kinetic", e.kinetic);
    out.series("strain", e.internal);
    out.series("external_work", e.external);
    out.series("damping", e.damping);
    if (s.has_absorbing_boundary()) out.series("absorbed", e.absorbed);
    out.series("energy_balance", e.balance());
    write_probes(out, probes, s.displacement(), s.internal_force(), s.velocity());
  };
  auto fields = [&]() { out.write_fields(s.time(), s.displacement(), s.velocity(), s.states()); };
  if (!restarted) {
    record();
    fields();
  }
  for (long long n = s.step_count() + 1; n <= nsteps; ++n) {
    s.step();
    const bool f_out = n % c.every == 0 || n == nsteps,
               s_out = n % c.series_every == 0 || n == nsteps;
    if ((f_out || s_out) && !s.finite()) {
      out.status("failed");
      out.close();
      throw RunError("explicit run became unstable (non-finite displacement) at step " +
                     std::to_string(n) + ", t=" + std::to_string(s.time()) + " s");
    }
    if (s_out) record();
    if (f_out) fields();
    progress.update(n, s.time());
    if (c.checkpoint_every > 0 && n % c.checkpoint_every == 0 && n < nsteps)
      write_explicit_checkpoint(opts, out, s);
    if (core::interrupted()) {
      // The checkpoint first: the outputs of the stop are not the uninterrupted run's.
      if (n < nsteps) write_explicit_checkpoint(opts, out, s);
      record();
      fields();
      out.status("interrupted");
      out.close();
      std::fprintf(stderr, "[%s] interrupted at step %lld; output in %s is complete up to here%s\n",
                   label.c_str(), n, opts.out_dir.c_str(), restart_hint(opts, n < nsteps).c_str());
      return 130;
    }
  }
  progress.finish(nsteps, s.time());
  return 0;
}

// Restores the solver of the case from a checkpoint opened by open_run_checkpoint (after the
// case is read, before any output): the analysis, the mesh and the state must fit the case.
// Returns the load steps a static run had accepted (0 for explicit runs).
long long restore_fem(const core::H5File& checkpoint, const FeModel& model, const RunOptions& opts,
                      ExplicitSolver* expl, NewtonSolver* newton) {
  const std::string where = "fdem run --restart: " + opts.restart;
  if (!expl && !newton)
    throw InputError(where + ": " + opts.case_path +
                     " is a strength_reduction analysis; it does not continue from a checkpoint");
  const std::string group = expl ? "/checkpoint/fem" : "/checkpoint/newton";
  if (!checkpoint.exists(group))
    throw InputError(where + ": a checkpoint of " + (expl ? "a static" : "an explicit") +
                     " FE run; " + opts.case_path + " is " + (expl ? "an explicit" : "a static") +
                     " analysis");
  const auto n =
      expl ? stored_explicit_size(checkpoint, group) : stored_newton_size(checkpoint, group);
  if (n.dofs != static_cast<std::size_t>(model.n_dofs()) ||
      n.points != static_cast<std::size_t>(model.n_points()))
    throw InputError(where + ": a checkpoint of a mesh of " + std::to_string(n.dofs) +
                     " dofs and " + std::to_string(n.points) + " Gauss points; the case has " +
                     std::to_string(model.n_dofs()) + " dofs and " +
                     std::to_string(model.n_points()));
  try {
    if (expl) {
      read_explicit_state(checkpoint, group, *expl);
      return 0;
    }
    return read_newton_state(checkpoint, group, *newton);
  } catch (const InputError& e) {
    throw InputError("fdem run --restart: " + std::string(e.what()));
  }
}

}  // namespace

void check_fem_case(const core::Json& root, const std::string& case_path) {
  Section sec(root, case_path);
  read_case(sec);
}

int run_fem_case(const core::Json& root, const RunOptions& opts) {
  const std::string where = "fdem run --restart";
  std::optional<core::H5File> checkpoint;  // checked before any work
  if (!opts.restart.empty()) checkpoint = core::open_run_checkpoint(opts.restart, "fem", where);
  Section sec(root, opts.case_path);
  const CaseSpec c = read_case(sec);
  auto model = build_fe_model(c.mesh, c.materials, c.plane, opts.case_path);
  if (c.type == "strength_reduction" && c.control.enabled)
    throw InputError(c.control.where + ": strength_reduction trials are load-controlled");
  for (const auto& b : c.boundary)
    if (b.type == "absorbing" && c.type != "explicit")
      throw InputError(b.where +
                       ": type absorbing (dashpots on the velocity) needs an explicit "
                       "analysis ($.analysis.type = \"explicit\")");
  // Refuses a mesh other than Q8 before any output exists.
  const auto second_gradient = make_second_gradient(c.second_gradient, *model);
  if (checkpoint && second_gradient)
    throw InputError(c.second_gradient.where +
                     ": a run with the second-gradient model cannot restart from a checkpoint "
                     "(none is written for it)");
  Loads loads = build_loads(c.boundary, c.gravity, model->mesh());
  if (c.gravity_follows_load || c.type == "strength_reduction")
    loads.gravity_scale = TimeFunction::table({0.0, c.t_end}, {0.0, c.t_end});
  const std::vector<Probe> probes = make_probes(c.probes, model->mesh());
  const std::string label = fs::path(opts.case_path).parent_path().filename().string();
  // The solvers refuse a too-large step or a bad control before any output exists.
  std::unique_ptr<ExplicitSolver> expl;
  std::unique_ptr<NewtonSolver> newton;
  if (c.type == "explicit") expl = std::make_unique<ExplicitSolver>(*model, loads, c.expl);
  if (c.type == "static") newton = make_newton(c, *model, loads, second_gradient.get());
  long long steps_done = 0;  // static: load steps accepted before a restart
  if (checkpoint) steps_done = restore_fem(*checkpoint, *model, opts, expl.get(), newton.get());
  std::fprintf(
      stderr, "[%s] %s: %d %s elements, %d nodes, %d Gauss points, %s analysis, %d thread(s)\n",
      label.c_str(), c.title.c_str(), model->n_elements(), model->mesh().type_names().c_str(),
      model->n_nodes(), model->n_points(), c.type.c_str(), omp_get_max_threads());
  std::optional<FeOutput> writer;
  if (checkpoint) {
    const core::OutputIndex index = core::read_output_index(*checkpoint);
    checkpoint.reset();
    core::restore_output(opts.restart, opts.out_dir, index);
    writer.emplace(opts.out_dir, *model, index.xdmf);
    std::fprintf(stderr, "[%s] restarted from %s at step %lld\n", label.c_str(),
                 opts.restart.c_str(), expl ? expl->step_count() : steps_done);
  } else {
    writer.emplace(opts.out_dir, *model, opts.case_path, opts.case_text, omp_get_max_threads());
  }
  FeOutput& out = *writer;
  int rc = 0;
  if (c.type == "strength_reduction") {
    NewtonOptions o = c.newton;
    o.t_end = c.t_end;
    rc = run_strength_reduction(c.mesh, c.materials, c.plane, loads, o, c.srm, out, opts, label);
  } else {
    rc = c.type == "static"
             ? run_static(c, *newton, second_gradient.get(), steps_done, probes, out, opts, label)
             : run_explicit(c, *expl, probes, out, opts, label);
  }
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
  return "A case file with a \"mesh\" section is a pure-FE run (docs/theory.md §3).\n\n" +
         core::docs_markdown(docs);
}

}  // namespace fdem::cases
