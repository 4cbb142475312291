#include "fem/material_state_io.hpp"

#include "core/error.hpp"
#include "core/h5_file.hpp"

namespace fdem::fem {

namespace {
constexpr std::size_t kStateColumns = 13;
}  // namespace

void write_material_states(core::H5File& f, const std::string& group,
                           std::span<const MaterialState> states) {
  std::vector<double> data;
  std::vector<std::int64_t> tags;
  data.reserve(states.size() * kStateColumns);
  tags.reserve(2 * states.size());
  for (const auto& st : states) {
    for (const Vec4* v : {&st.stress, &st.strain, &st.plastic_strain})
      data.insert(data.end(), v->data(), v->data() + 4);
    data.push_back(st.eq_plastic_strain);
    tags.insert(tags.end(), {st.slot, st.regime});
  }
  f.write(group + "/states", data, {states.size(), kStateColumns});
  f.write(group + "/state_tags", tags, {states.size(), 2});
}

std::vector<MaterialState> read_material_states(const core::H5File& f, const std::string& group,
                                                std::size_t n_points) {
  const auto data = f.read_doubles_exactly(group + "/states", n_points * kStateColumns);
  const auto tags = f.read_ints(group + "/state_tags");
  if (tags.size() != 2 * n_points)
    throw InputError(f.path() + ": " + group + "/state_tags: " + std::to_string(tags.size()) +
                     " values, expected " + std::to_string(2 * n_points));
  std::vector<MaterialState> states(n_points);
  for (std::size_t p = 0; p < n_points; ++p) {
    const double* d = data.data() + p * kStateColumns;
    MaterialState& st = states[p];
    st.stress = Vec4(d[0], d[1], d[2], d[3]);
    st.strain = Vec4(d[4], d[5], d[6], d[7]);
    st.plastic_strain = Vec4(d[8], d[9], d[10], d[11]);
    st.eq_plastic_strain = d[12];
    st.slot = tags[2 * p];
    st.regime = static_cast<int>(tags[2 * p + 1]);
  }
  return states;
}

}  // namespace fdem::fem
