#include "cases/bench_capacity.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"

extern char** environ;

namespace fdem::cases {
namespace {

using Values = std::map<std::string, double>;

// Options added to every child: the 1-vs-N thread check is not timed, leave it out.
std::vector<std::string> quiet_options(const std::string& bench) {
  if (bench == "dem" || bench == "surface") return {"--no-thread-check"};
  return {};
}

struct Child {
  pid_t pid = -1;
  std::string out;  // file holding its standard output
};

// Starts this program again as `fdem bench <bench> OPTIONS --threads <threads>`, standard
// output to a temporary file (standard error stays the terminal's).
Child start(const std::string& bench, const std::vector<std::string>& options, int threads) {
  char name[] = "/tmp/fdem_capacity_XXXXXX";
  const int fd = mkstemp(name);
  if (fd < 0) throw RunError("bench --capacity: cannot create a temporary file in /tmp");
  close(fd);
  std::vector<std::string> args = {"fdem", "bench", bench};
  args.insert(args.end(), options.begin(), options.end());
  for (const auto& o : quiet_options(bench)) args.push_back(o);
  args.push_back("--threads");
  args.push_back(std::to_string(threads));
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, name, O_WRONLY | O_TRUNC, 0600);
  Child c;
  c.out = name;
  const int rc = posix_spawn(&c.pid, "/proc/self/exe", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    std::remove(name);
    throw RunError(std::string("bench --capacity: cannot start /proc/self/exe: ") +
                   std::strerror(rc));
  }
  return c;
}

// Waits for the child; returns its exit code and its key=value lines in `values`.
int finish(const Child& c, Values& values) {
  int status = 0;
  while (waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::ifstream in(c.out);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    char* end = nullptr;
    const double v = std::strtod(line.c_str() + eq + 1, &end);
    if (end != line.c_str() + eq + 1) values[line.substr(0, eq)] = v;
  }
  std::remove(c.out.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 2;
}

// Runs `copies` children of `threads` threads at the same time.
int run_together(const std::string& bench, const std::vector<std::string>& options, int copies,
                 int threads, std::vector<Values>& out) {
  std::vector<Child> kids;
  for (int k = 0; k < copies; ++k) kids.push_back(start(bench, options, threads));
  out.assign(copies, {});
  int rc = 0;
  for (int k = 0; k < copies; ++k) {
    const int r = finish(kids[k], out[k]);
    if (r != 0 && rc == 0) rc = r;
  }
  return rc;
}

double throughput(const CapacityFigure& f, double v) { return f.is_time ? 1.0 / v : v; }

}  // namespace

std::vector<CapacityFigure> capacity_figures(const std::string& bench) {
  if (bench == "dem") return {{"particle_steps_per_s"}};
  if (bench == "fem")
    return {{"q4_element_steps_per_s"}, {"q8_element_steps_per_s"}, {"newton_assembly_s", true}};
  if (bench == "surface" || bench == "bridging") return {{"step_s", true}};
  if (bench == "fe2") return {{"rve_solves_per_s"}};
  return {};
}

bool wants_capacity(int argc, char** argv) {
  for (int k = 0; k < argc; ++k)
    if (!std::strcmp(argv[k], "--capacity")) return true;
  return false;
}

int bench_capacity(const std::string& bench, int argc, char** argv) {
  const auto figures = capacity_figures(bench);
  if (figures.empty()) throw InputError("fdem bench " + bench + ": --capacity is not available");
  int n = 2;
  std::vector<std::string> options;
  for (int k = 0; k < argc; ++k) {
    const std::string o = argv[k];
    if (o == "--help" || o == "-h") {
      std::printf(
          "usage: fdem bench %s --capacity [--threads N] [options of fdem bench %s]\n"
          "Runs the benchmark with N threads (default 2), then N 1-thread copies at once, and\n"
          "prints copyK_<figure>, capacity_<figure> (the copies' throughputs added),\n"
          "threads_N_<figure> and efficiency_<figure> = N-thread throughput / capacity.\n",
          bench.c_str(), bench.c_str());
      return 0;
    }
    if (o == "--capacity") continue;
    if (o == "--threads") {
      const std::string v = k + 1 < argc ? argv[++k] : "";
      char* end = nullptr;
      const long x = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || x < 2 || x > 64)
        throw InputError("fdem bench " + bench +
                         " --capacity: --threads must be in [2, 64], got \"" + v + "\"");
      n = static_cast<int>(x);
      continue;
    }
    options.push_back(o);
  }
  std::vector<Values> copies, multi;
  // The N-thread run first, then the N copies at once.
  int rc = run_together(bench, options, 1, n, multi);
  if (rc == 0) rc = run_together(bench, options, n, 1, copies);
  if (rc != 0) {
    std::fprintf(stderr, "fdem bench %s --capacity: a run failed (exit code %d)\n", bench.c_str(),
                 rc);
    return rc;
  }
  std::printf("benchmark=%s\ncapacity_copies=%d\nthreads=%d\n", bench.c_str(), n, n);
  for (const auto& f : figures) {
    double sum = 0;
    bool complete = multi[0].count(f.key) > 0;
    for (int k = 0; k < n; ++k) {
      if (!copies[k].count(f.key)) {
        complete = false;
        continue;
      }
      const double v = copies[k].at(f.key);
      std::printf("copy%d_%s=%.4g\n", k + 1, f.key.c_str(), v);
      sum += throughput(f, v);
    }
    if (!complete) {
      std::fprintf(stderr, "fdem bench %s --capacity: a run did not print %s\n", bench.c_str(),
                   f.key.c_str());
      return 2;
    }
    const double nt = multi[0].at(f.key);
    // A time is printed as the time the copies take per unit of work together.
    std::printf("capacity_%s=%.4g\nthreads_%d_%s=%.4g\nefficiency_%s=%.3f\n", f.key.c_str(),
                f.is_time ? 1.0 / sum : sum, n, f.key.c_str(), nt, f.key.c_str(),
                throughput(f, nt) / sum);
  }
  return 0;
}

}  // namespace fdem::cases
