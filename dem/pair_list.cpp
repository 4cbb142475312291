#include "dem/pair_list.hpp"

#include <algorithm>

namespace fdem::dem {

std::int32_t PairList::find(std::int32_t a, std::int32_t b) const {
  const auto first = j.begin() + start[a];
  const auto last = j.begin() + start[a + 1];
  const auto it = std::lower_bound(first, last, b);
  return (it != last && *it == b) ? static_cast<std::int32_t>(it - j.begin()) : -1;
}

void PairList::build_reverse(std::size_t n) {
  rstart.assign(n + 1, 0);
  for (auto b : j) ++rstart[b + 1];
  for (std::size_t k = 0; k < n; ++k) rstart[k + 1] += rstart[k];
  rpair.resize(j.size());
  std::vector<std::int32_t> fill(rstart.begin(), rstart.end() - 1);
  // Pairs are visited in increasing index, so each particle's reverse list is sorted.
  for (std::size_t p = 0; p < j.size(); ++p) rpair[fill[j[p]]++] = static_cast<std::int32_t>(p);
}

}  // namespace fdem::dem
