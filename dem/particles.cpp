#include "dem/particles.hpp"

namespace fdem::dem {

void Particles::add(std::int64_t user_id, Vec2 pos, double radius, double mass, Vec2 vel,
                    double spin) {
  x.push_back(pos.x());
  y.push_back(pos.y());
  vx.push_back(vel.x());
  vy.push_back(vel.y());
  theta.push_back(0.0);
  omega.push_back(spin);
  r.push_back(radius);
  m.push_back(mass);
  inv_m.push_back(1.0 / mass);
  inv_I.push_back(2.0 / (mass * radius * radius));
  fx.push_back(0.0);
  fy.push_back(0.0);
  t.push_back(0.0);
  id.push_back(user_id);
}

namespace {
template <typename T>
void apply(std::vector<T>& a, const std::vector<std::int32_t>& perm, std::vector<T>& scratch) {
  scratch.resize(a.size());
  for (std::size_t k = 0; k < perm.size(); ++k) scratch[k] = a[perm[k]];
  a.swap(scratch);
}
}  // namespace

void Particles::permute(const std::vector<std::int32_t>& perm) {
  std::vector<double> s;
  for (auto* a : {&x, &y, &vx, &vy, &theta, &omega, &r, &m, &inv_m, &inv_I, &fx, &fy, &t})
    apply(*a, perm, s);
  for (auto* a : {&ext_fx, &ext_fy, &ext_t})
    if (!a->empty()) apply(*a, perm, s);
  std::vector<std::int64_t> si;
  apply(id, perm, si);
}

void Particles::clear() { *this = Particles{}; }

}  // namespace fdem::dem
