// What the `fdem bench` programs share: an integer option's value and a wall-clock interval.
#pragma once

#include <chrono>
#include <exception>
#include <string>

#include "core/error.hpp"

namespace fdem::cases {

// The integer value of option `option` of `fdem bench <bench>`, or a clear input error.
inline long bench_integer(const std::string& bench, const std::string& option,
                          const std::string& value) {
  try {
    std::size_t used = 0;
    const long x = std::stol(value, &used);
    if (used == value.size()) return x;
  } catch (const std::exception&) {
  }
  throw InputError("fdem bench " + bench + ": " + option + " needs an integer, got \"" + value +
                   "\"");
}

// argv[k] is an option that takes an integer: reads argv[k + 1] (and moves k to it).
inline long bench_integer_arg(const std::string& bench, int argc, char** argv, int& k) {
  const std::string option = argv[k];
  if (k + 1 >= argc) throw InputError("fdem bench " + bench + ": " + option + " needs a value");
  return bench_integer(bench, option, argv[++k]);
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace fdem::cases
