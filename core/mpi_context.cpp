#include "core/mpi_context.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

#ifdef FDEM_WITH_MPI
#include <mpi.h>
#endif

namespace fdem::core::mpi {

#ifdef FDEM_WITH_MPI
namespace {
bool g_initialized = false;  // by a Session (not by a launcher-less process)

// Started by an MPI launcher (mpirun / mpiexec of OpenMPI, MPICH's Hydra, Slurm's PMI):
// without one, a process is a single rank and does not pay for MPI's start-up.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

bool active() {
  if (!g_initialized) return false;
  int fin = 0;
  MPI_Finalized(&fin);
  return !fin;
}

int checked_count(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("MPI message of " + std::to_string(n) +
                             " bytes is above the 2 GiB an MPI count can hold");
  return static_cast<int>(n);
}

// counts and displacements of a gatherv from each rank's size.
std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> d(counts.size(), 0);
  std::size_t total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    d[r] = checked_count(total);
    total += static_cast<std::size_t>(counts[r]);
  }
  checked_count(total);
  return d;
}
}  // namespace

bool enabled() { return true; }

Session::Session(int* argc, char*** argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  g_initialized = true;
}

Session::~Session() {
  if (active()) MPI_Finalize();
}

int rank() {
  if (!active()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int size() {
  if (!active()) return 1;
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

void barrier() {
  if (active()) MPI_Barrier(MPI_COMM_WORLD);
}

bool any(bool v) {
  if (!active()) return v;
  int in = v ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
  return out != 0;
}

double max(double v) {
  if (!active()) return v;
  double out = v;
  MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

std::int64_t sum(std::int64_t v) {
  if (!active()) return v;
  long long in = v, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  return out;
}

namespace {
std::vector<char> gather_bytes(std::span<const char> mine, std::vector<std::int64_t>* counts,
                               bool all) {
  const int n = size();
  std::vector<int> c(n, 0);
  const int my = checked_count(mine.size());
  if (all)
    MPI_Allgather(&my, 1, MPI_INT, c.data(), 1, MPI_INT, MPI_COMM_WORLD);
  else
    MPI_Gather(&my, 1, MPI_INT, c.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<char> out;
  std::vector<int> d;
  if (all || rank() == 0) {
    d = displacements(c);
    out.resize(static_cast<std::size_t>(d.back()) + static_cast<std::size_t>(c.back()));
    if (counts) counts->assign(c.begin(), c.end());
  }
  if (all)
    MPI_Allgatherv(mine.data(), my, MPI_CHAR, out.data(), c.data(), d.data(), MPI_CHAR,
                   MPI_COMM_WORLD);
  else
    MPI_Gatherv(mine.data(), my, MPI_CHAR, out.data(), c.data(), d.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
  return out;
}
}  // namespace

std::vector<char> allgather(std::span<const char> mine, std::vector<std::int64_t>* counts) {
  if (!active()) {
    if (counts) counts->assign(1, static_cast<std::int64_t>(mine.size()));
    return {mine.begin(), mine.end()};
  }
  return gather_bytes(mine, counts, true);
}

std::vector<char> gather_to_root(std::span<const char> mine, std::vector<std::int64_t>* counts) {
  if (!active()) {
    if (counts) counts->assign(1, static_cast<std::int64_t>(mine.size()));
    return {mine.begin(), mine.end()};
  }
  return gather_bytes(mine, counts, false);
}

void broadcast(std::vector<char>& bytes) {
  if (!active()) return;
  long long n = static_cast<long long>(bytes.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  bytes.resize(static_cast<std::size_t>(n));
  MPI_Bcast(bytes.data(), checked_count(bytes.size()), MPI_CHAR, 0, MPI_COMM_WORLD);
}

void abort(int code) {
  if (active()) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

#else  // one rank: every collective is the identity

bool enabled() { return false; }
// Started as one of several ranks by a launcher: each process would run the whole case
// into the same folder. Refused before any work.
Session::Session(int*, char***) {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    const char* n = std::getenv(v);
    if (n && std::atoi(n) > 1) {
      std::fprintf(stderr,
                   "fdem: error: started as one of %s MPI ranks, but this fdem is built without "
                   "MPI (FDEM_MPI=OFF, docs/building.md); run it without mpirun\n",
                   n);
      std::exit(1);
    }
  }
}
Session::~Session() = default;
int rank() { return 0; }
int size() { return 1; }
void barrier() {}
bool any(bool v) { return v; }
double max(double v) { return v; }
std::int64_t sum(std::int64_t v) { return v; }
std::vector<char> allgather(std::span<const char> mine, std::vector<std::int64_t>* counts) {
  if (counts) counts->assign(1, static_cast<std::int64_t>(mine.size()));
  return {mine.begin(), mine.end()};
}
std::vector<char> gather_to_root(std::span<const char> mine, std::vector<std::int64_t>* counts) {
  return allgather(mine, counts);
}
void broadcast(std::vector<char>&) {}
void abort(int code) { std::exit(code); }
#endif

}  // namespace fdem::core::mpi
