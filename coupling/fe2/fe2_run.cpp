#include "coupling/fe2/fe2_run.hpp"

#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/interrupt.hpp"
#include "core/mpi_context.hpp"
#include "core/progress.hpp"
#include "coupling/fe2/fe2_distribution.hpp"
#include "coupling/fe2/fe2_restart.hpp"

namespace fdem::fe2 {
namespace {
namespace fs = std::filesystem;

// A log message on stderr (with progress on; rank 0 of several).
void log_line(const Fe2RunOptions& o, const std::string& m) {
  if (o.progress && core::mpi::root())
    std::fprintf(stderr, "[%s] %s\n", o.label.c_str(), m.c_str());
}

// The RVEs whose last update failed (the first five), for the message of a failed run.
std::string failure_report(const RveMaterial& mat, const fem::FeModel& model) {
  std::ostringstream m;
  const auto fails = mat.failures();
  for (std::size_t i = 0; i < fails.size() && i < 5; ++i) {
    const auto& [q, in] = fails[i];
    const int e = model.point_element(static_cast<int>(q));
    m << "\n  RVE at element " << e << ", Gauss point " << q - model.first_point(e);
    if (in.failure == "no equilibrium")
      m << " did not reach equilibrium: unbalanced force ratio " << core::fmt(in.unbalanced)
        << " > " << core::fmt(mat.options().solve.tol_unbalanced) << " after " << in.steps
        << " DEM steps";
    else
      m << " failed: " << in.failure;
  }
  if (fails.size() > 5) m << "\n  ... and " << fails.size() - 5 << " more RVEs";
  return m.str();
}

class Fe2Run {
 public:
  Fe2Run(fem::NewtonSolver& solver, RveMaterial& material, const fem::NewtonOptions& newton,
         const CheckpointCounters& from, const Fe2RunOptions& o)
      : solver_(solver),
        mat_(material),
        newton_(newton),
        o_(o),
        step_(from.step),
        settles_(from.settle_events) {
    // Over MPI ranks: rank 0 writes the output (fe2_distribution.hpp).
    if (core::mpi::size() > 1)
      dist_ = std::make_unique<Fe2Distribution>(mat_, solver.model(), o.balance_tolerance);
    core::mpi::on_root([&] {
      out_ = std::make_unique<Fe2Output>(o.out_dir, solver.model(), material, o.rve_points,
                                         o.case_path, o.case_text, omp_get_max_threads());
    });
    for (const auto& p : o.rve_points)
      rve_slots_.push_back(solver.model().first_point(p.element) + p.point);
  }
  int run();

 private:
  void record(const fem::NewtonStepReport& r) {
    on_out([&] {
      out_->record(solver_, r, settles_, shortcut_error_, !newton_.control_weights.empty());
    });
  }
  // Output (rank 0 only; a failure there stops every rank).
  template <class F>
  void on_out(F&& fn) {
    core::mpi::on_root([&] { fn(); });
  }
  void snapshot() {
    if (dist_) dist_->gather_to_root(&rve_slots_, true);
    on_out([&] { out_->snapshot(solver_); });
    if (dist_) dist_->release_gathered();
  }
  void checkpoint(const std::string& name) {
    if (dist_) dist_->gather_to_root(nullptr, false);
    on_out([&] {
      write_checkpoint((fs::path(o_.out_dir) / name).string(), solver_, mat_, {step_, settles_});
    });
    if (dist_) dist_->release_gathered();
  }
  bool step();
  bool settle();
  int interrupted();
  [[noreturn]] void fail(const RunError& e);
  int complete();

  fem::NewtonSolver& solver_;
  RveMaterial& mat_;
  const fem::NewtonOptions& newton_;
  const Fe2RunOptions& o_;
  long long step_;
  int settles_;                // settle events so far (settle.max_events), continued by a restart
  double shortcut_error_ = 0;  // largest deviation of a confirmed prediction, last step
  bool interrupt_ = false;     // some rank was interrupted (checked after each step)
  std::unique_ptr<Fe2Distribution> dist_;  // over MPI ranks only
  std::unique_ptr<Fe2Output> out_;         // rank 0 only
  std::vector<std::int64_t> rve_slots_;    // of o.rve_points
};

int Fe2Run::run() {
  // The pure-DEM reference first: it is a property of the RVE, and a failing FE² run
  // still has it to compare with.
  if (o_.dem_reference.enabled && o_.restart.empty())
    on_out([&] {
      run_dem_reference(
          o_.dem_reference, mat_, [this](const std::string& n, double v) { out_->series(n, v); },
          o_.label);
    });
  record(fem::NewtonStepReport{});
  snapshot();
  core::Progress progress(o_.label, 0, o_.progress && core::mpi::root());
  try {
    while (!solver_.finished()) {
      if (!step()) continue;
      if (dist_ ? interrupt_ : core::interrupted()) return interrupted();
    }
  } catch (const RunError& e) {
    fail(e);
  }
  progress.finish(step_, solver_.time());
  return complete();
}

// One load step and its output. False: the step stalled and the RVEs settled (the next
// call tries again from the settled state).
bool Fe2Run::step() {
  fem::NewtonStepReport r;
  try {
    r = solver_.step();
  } catch (const RunError&) {
    if (settles_ >= o_.settle.max_events || !settle()) throw;
    return false;
  }
  ++step_;
  if (dist_) interrupt_ = dist_->after_step();  // every RVE's info and counters everywhere
  shortcut_error_ = mat_.take_shortcut_error();
  record(r);
  if (o_.progress && core::mpi::root())
    std::fprintf(stderr,
                 "[%s] step %lld t=%.6g dt=%.3g: %d iterations%s, %lld RVE solves (%lld DEM "
                 "steps) so far\n",
                 o_.label.c_str(), step_, r.t, r.dt, r.iterations,
                 r.cuts ? (", " + std::to_string(r.cuts) + " cuts").c_str() : "",
                 static_cast<long long>(mat_.solves()), static_cast<long long>(mat_.dem_steps()));
  if (step_ % o_.every == 0 || solver_.finished()) snapshot();
  if (o_.checkpoint_every > 0 && step_ % o_.checkpoint_every == 0)
    checkpoint("checkpoint_" + std::to_string(step_) + ".h5");
  return true;
}

// A stall at dt_min: if metastable RVEs are the cause, they settle. False: none moved.
bool Fe2Run::settle() {
  const auto changed = settle_rves(solver_, mat_, newton_, o_.settle.threshold);
  if (changed.empty()) return false;
  ++settles_;
  const fem::FeModel& model = solver_.model();
  const int first = model.point_element(static_cast<int>(changed[0]));
  std::ostringstream m;
  m << "t=" << core::fmt(solver_.time()) << ": Newton stalled; " << changed.size()
    << " metastable RVE(s) settled at their fixed cells (first: element " << first
    << ", Gauss point " << changed[0] - model.first_point(first)
    << "); going on from that state (settle event " << settles_ << " of " << o_.settle.max_events
    << ")";
  log_line(o_, m.str());
  return true;
}

int Fe2Run::interrupted() {
  snapshot();
  checkpoint("checkpoint_last.h5");
  on_out([&] {
    out_->status("interrupted");
    out_->close();
    std::fprintf(stderr, "[%s] interrupted at t=%g; output and checkpoint_last.h5 in %s\n",
                 o_.label.c_str(), solver_.time(), o_.out_dir.c_str());
  });
  return 130;
}

// The last converged state stays: fields, and a checkpoint to continue from.
void Fe2Run::fail(const RunError& e) {
  std::ostringstream m;
  if (dist_) dist_->share_failures();  // the failed RVEs of every rank, named by rank 0
  m << e.what() << failure_report(mat_, solver_.model());
  snapshot();
  checkpoint("checkpoint_last.h5");
  on_out([&] {
    out_->status("failed");
    out_->close();
  });
  m << "\n  the last converged state (t=" << solver_.time() << ") is in " << o_.out_dir
    << "/run.h5 and checkpoint_last.h5";
  throw RunError(m.str());
}

int Fe2Run::complete() {
  if (o_.checkpoint_every > 0) checkpoint("checkpoint_last.h5");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - o_.started).count();
  const long long moved = dist_ ? dist_->moved() : 0;
  on_out([&] {
    out_->series("wall_time", wall);
    out_->status("completed");
    out_->close();
    std::fprintf(
        stderr, "[%s] done in %.1f s: %lld RVE solves (%lld warm, %lld continued), %lld DEM steps",
        o_.label.c_str(), wall, static_cast<long long>(mat_.solves()),
        static_cast<long long>(mat_.warm_solves()), static_cast<long long>(mat_.continued_solves()),
        static_cast<long long>(mat_.dem_steps()));
    if (core::mpi::size() > 1)
      std::fprintf(stderr, " on %d ranks (%lld RVE moves)", core::mpi::size(), moved);
    std::fprintf(stderr, "; %s/run.h5 (+ run.xmf, rve.h5)\n", o_.out_dir.c_str());
  });
  return 0;
}
}  // namespace

int run_fe2(fem::NewtonSolver& solver, RveMaterial& material, const fem::NewtonOptions& newton,
            const CheckpointCounters& from, const Fe2RunOptions& options) {
  if (!options.restart.empty())
    core::mpi::on_root([&] {
      keep_earlier_output(options.out_dir, from.step,
                          [&](const std::string& m) { log_line(options, m); });
    });
  Fe2Run run(solver, material, newton, from, options);
  return run.run();
}

}  // namespace fdem::fe2
