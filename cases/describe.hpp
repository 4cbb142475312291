#pragma once
// `fdem describe [dem|fem|all]`: the case-file reference, from the declarations of the
// section readers (core::Section in describing mode). docs/case_reference.md is its output.
#include <string>

#include "cases/run_options.hpp"

namespace fdem::cases {

std::string describe_cases(const std::string& what);

}  // namespace fdem::cases
