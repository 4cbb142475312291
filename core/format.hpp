#pragma once
// Numbers in messages: "%.4g" (2.661e-05, not std::to_string's 0.000027).
#include <cstdio>
#include <string>

namespace fdem::core {

inline std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace fdem::core
