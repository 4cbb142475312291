#include "coupling/fe2/rve_message.hpp"

#include <array>

#include "coupling/fe2/fe2_checkpoint.hpp"

namespace fdem::fe2 {

void put_snapshot(core::ByteWriter& w, const RveSnapshot& s) {
  const auto& p = s.particles;
  w.put_array(std::span<const std::int64_t>(p.id));
  for (const auto& f : dem::kDiskFields) w.put_array(std::span<const double>(p.*f.member));
  for (int i = 0; i < 4; ++i) w.put(s.h(i / 2, i % 2));
  w.put(static_cast<std::uint64_t>(s.history.size()));
  for (const auto& h : s.history) {
    w.put(h.id_i);
    w.put(h.id_j);
    for (const auto& f : dem::kPairSprings) w.put(h.state.*f.member);
    for (const auto& f : dem::kPairFlags) w.put(h.state.*f.member);
  }
  w.put(s.broken_bonds);
}

RveSnapshot get_snapshot(core::ByteReader& r) {
  RveSnapshot s;
  auto& p = s.particles;
  r.get_array(p.id);
  for (const auto& f : dem::kDiskFields) r.get_array(p.*f.member);
  for (int i = 0; i < 4; ++i) s.h(i / 2, i % 2) = r.get<double>();
  s.history.resize(static_cast<std::size_t>(r.get<std::uint64_t>()));
  for (auto& h : s.history) {
    h.id_i = r.get<std::int64_t>();
    h.id_j = r.get<std::int64_t>();
    for (const auto& f : dem::kPairSprings) h.state.*f.member = r.get<double>();
    for (const auto& f : dem::kPairFlags) h.state.*f.member = r.get<std::uint8_t>();
  }
  s.broken_bonds = r.get<std::int64_t>();
  return s;
}

void put_info(core::ByteWriter& w, const RvePointInfo& in) {
  double row[kCheckpointInfoColumns];
  checkpoint_info_row(in, row);
  w.put(row);
}

RvePointInfo get_info(core::ByteReader& r) {
  const auto row = r.get<std::array<double, kCheckpointInfoColumns>>();
  return checkpoint_point_info(row.data());
}

void put_failure(core::ByteWriter& w, const RvePointInfo& in) {
  put_info(w, in);
  w.put_array(std::span<const char>(in.failure.data(), in.failure.size()));
}

RvePointInfo get_failure(core::ByteReader& r) {
  RvePointInfo in = get_info(r);
  std::vector<char> m;
  r.get_array(m);
  in.failure.assign(m.begin(), m.end());
  return in;
}

}  // namespace fdem::fe2
