#pragma once
// The Gauss-point states of a solver (MaterialState) in a checkpoint group, doubles stored
// exactly (core/run_checkpoint.hpp; explicit and static FE checkpoints share the layout):
//   <group>/states (n_points, 13): stress (4), strain (4), plastic_strain (4),
//            eq_plastic_strain;  <group>/state_tags (n_points, 2): slot, regime
#include <span>
#include <string>
#include <vector>

#include "fem/material.hpp"

namespace fdem::core {
class H5File;
}

namespace fdem::fem {

void write_material_states(core::H5File& f, const std::string& group,
                           std::span<const MaterialState> states);
// The states of `n_points` Gauss points; another count is an InputError naming the file.
std::vector<MaterialState> read_material_states(const core::H5File& f, const std::string& group,
                                                std::size_t n_points);

}  // namespace fdem::fem
