#pragma once
// The MPI context of a run (docs/theory.md §11, docs/user_guide.md "Running on several
// ranks"): init and finalize, this process's rank, and the few collectives the distributed
// FE² run needs, as wrappers that are the only MPI calls of fdem. Built without FDEM_MPI,
// or started without mpirun (no launcher in the environment), or before a Session exists
// (the tests that call a runner directly), there is one rank and every collective is the
// identity: the same code path serves 1 and N ranks.
//
// Every collective must be called by every rank in the same order; the FE² run guarantees
// that by running the same (replicated) macro solver on every rank.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace fdem::core::mpi {

// True when fdem was built with MPI (CMake option FDEM_MPI).
bool enabled();

// MPI_Init_thread (MPI_THREAD_FUNNELED: only the main thread, outside OpenMP regions,
// calls MPI) when the process was started by an MPI launcher; MPI_Finalize at the end.
class Session {
 public:
  Session(int* argc, char*** argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

int rank();
int size();
inline bool root() { return rank() == 0; }

void barrier();
bool any(bool v);  // logical or over the ranks
double max(double v);
std::int64_t sum(std::int64_t v);
// Every rank's bytes, concatenated in rank order; counts (optional) gets each rank's size.
std::vector<char> allgather(std::span<const char> mine,
                            std::vector<std::int64_t>* counts = nullptr);
// The same, received by rank 0 only (the others get an empty vector).
std::vector<char> gather_to_root(std::span<const char> mine,
                                 std::vector<std::int64_t>* counts = nullptr);
// Rank 0's bytes on every rank.
void broadcast(std::vector<char>& bytes);
// Ends every rank of the run with `code` (a failure only one rank knows of: the others
// would wait forever at the next collective).
[[noreturn]] void abort(int code);

// Runs fn on rank 0 first, then on the others (e.g. a preparation that rank 0 caches in a
// file the others then read). If rank 0's fn throws, the others throw a RunError saying
// so instead of running theirs, and rank 0's exception goes on.
template <class F>
void root_first(F&& fn);
// Runs fn on rank 0 only (output files), the others waiting: if it throws, rank 0's
// exception goes on and the others throw a RunError, so that every rank stops together.
template <class F>
void on_root(F&& fn);

}  // namespace fdem::core::mpi

#include <exception>

#include "core/error.hpp"

namespace fdem::core::mpi {
template <class F>
void on_root(F&& fn) {
  if (size() == 1) {
    fn();
    return;
  }
  std::exception_ptr e;
  if (root()) try {
      fn();
    } catch (...) {
      e = std::current_exception();
    }
  const bool failed = any(e != nullptr);
  if (e) std::rethrow_exception(e);
  if (failed) throw RunError("rank 0 failed (its message above)");
}
template <class F>
void root_first(F&& fn) {
  on_root(fn);
  if (!root()) fn();
}
}  // namespace fdem::core::mpi
