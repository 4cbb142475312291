#pragma once
// `fdem bench <name> --capacity`: how much of the machine's capacity a multi-threaded run
// uses (docs/performance.md, "the capacity rule"). The capacity of N cores is N 1-thread
// copies of the same benchmark running at once, their throughputs added; the efficiency is
// the N-thread throughput over that sum. The copies and the N-thread run are separate
// processes (this program started again), so each copy is exactly the 1-thread benchmark.
#include <string>
#include <vector>

namespace fdem::cases {

// One figure of a benchmark's key=value output that the capacity is judged on.
struct CapacityFigure {
  std::string key;
  bool is_time = false;  // seconds (throughput = 1 / value) instead of a rate
};

// The figures of each benchmark (one place: a new benchmark adds its line in the .cpp).
std::vector<CapacityFigure> capacity_figures(const std::string& bench);

// True if `--capacity` is among the options (then bench_capacity runs instead).
bool wants_capacity(int argc, char** argv);

// Runs `fdem bench <bench> OPTIONS --threads 1` N times at once and `... --threads N` alone
// (N from --threads, default 2; --capacity and --threads are taken out of OPTIONS), and
// prints key=value lines: per figure the copies' values, capacity_<key> (the sum of their
// throughputs), n_threads_<key> and efficiency_<key>. Returns the first failing child's exit
// code, else 0. Throws InputError on a bad --threads.
int bench_capacity(const std::string& bench, int argc, char** argv);

}  // namespace fdem::cases
