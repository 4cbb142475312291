#include "coupling/bridging/bridging_zone.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/format.hpp"

namespace fdem::bridging {
namespace {

double distance(const std::vector<Segment>& segs, const Vec2& x) {
  double d2 = std::numeric_limits<double>::infinity();
  for (const auto& s : segs) {
    const Vec2 e = s[1] - s[0];
    const double l2 = e.squaredNorm();
    const double t = l2 > 0 ? std::clamp((x - s[0]).dot(e) / l2, 0.0, 1.0) : 0.0;
    d2 = std::min(d2, (x - s[0] - t * e).squaredNorm());
  }
  return std::sqrt(d2);
}

std::vector<Segment> polyline(const std::vector<Vec2>& p) {
  std::vector<Segment> s;
  for (std::size_t k = 0; k + 1 < p.size(); ++k) s.push_back({p[k], p[k + 1]});
  return s;
}

// Orders a connected chain of segments into a polyline (end points matched to a relative
// tolerance of the chain's size).
std::vector<Vec2> chain_points(std::vector<Segment> segs, const std::string& where) {
  if (segs.empty()) throw InputError(where + ": an empty side");
  double size = 0;
  for (const auto& s : segs) size = std::max(size, (s[1] - s[0]).norm());
  const double tol = 1e-9 * std::max(size, 1e-300);
  std::vector<Vec2> pts{segs[0][0], segs[0][1]};
  segs.erase(segs.begin());
  while (!segs.empty()) {
    bool found = false;
    for (std::size_t k = 0; k < segs.size() && !found; ++k) {
      const auto& s = segs[k];
      for (int end = 0; end < 2 && !found; ++end) {
        if ((s[end] - pts.back()).norm() < tol) {
          pts.push_back(s[1 - end]);
          found = true;
        } else if ((s[end] - pts.front()).norm() < tol) {
          pts.insert(pts.begin(), s[1 - end]);
          found = true;
        }
        if (found) segs.erase(segs.begin() + static_cast<std::ptrdiff_t>(k));
      }
    }
    if (!found) throw InputError(where + ": the edges of a side do not form one connected chain");
  }
  return pts;
}

}  // namespace

bool Band::contains(const Vec2& q) const {
  bool in = false;
  const auto& p = outline;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    const Vec2 &a = p[i], &b = p[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  if (in) return true;
  // On the outline (within round-off of its size) counts as inside.
  std::vector<Segment> edges;
  for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) edges.push_back({p[j], p[i]});
  double size = 0;
  for (const auto& e : edges) size = std::max(size, (e[1] - e[0]).norm());
  return distance(edges, q) <= 1e-12 * size;
}

double Band::coordinate(const Vec2& x) const {
  const double a = distance(fe_side, x), b = distance(dem_side, x);
  return a + b > 0 ? a / (a + b) : 0.5;
}

const Band* BridgingZone::band_of(const Vec2& x) const {
  for (const auto& b : bands)
    if (b.contains(x)) return &b;
  return nullptr;
}

double BridgingZone::dem_weight(const Vec2& x) const {
  const Band* b = band_of(x);
  if (!b) return 1.0;
  // With a margin the weight reaches 1 a distance dem_margin before the DEM side (5.3).
  const double a = distance(b->fe_side, x), c = distance(b->dem_side, x) - dem_margin;
  const double xi = c <= 0 ? 1.0 : a + c > 0 ? a / (a + c) : 0.5;
  return profile == WeightProfile::Linear ? xi : xi * xi * (3 - 2 * xi);
}

double BridgingZone::fe_weight(const Vec2& x) const {
  return contains(x) ? 1.0 - dem_weight(x) : 1.0;
}

Band box_band(const Vec2& lo, const Vec2& hi, BoxSide fe_side) {
  Band z;
  const Vec2 a = lo, b(hi.x(), lo.y()), c = hi, d(lo.x(), hi.y());
  z.outline = {a, b, c, d};
  const Segment left{a, d}, right{b, c}, bottom{a, b}, top{d, c};
  switch (fe_side) {
    case BoxSide::Left:
      z.fe_side = {left};
      z.dem_side = {right};
      break;
    case BoxSide::Right:
      z.fe_side = {right};
      z.dem_side = {left};
      break;
    case BoxSide::Bottom:
      z.fe_side = {bottom};
      z.dem_side = {top};
      break;
    case BoxSide::Top:
      z.fe_side = {top};
      z.dem_side = {bottom};
      break;
  }
  return z;
}

Band polygon_band(std::vector<Vec2> outline, const std::vector<Vec2>& fe_line,
                  const std::vector<Vec2>& dem_line) {
  Band z;
  z.outline = std::move(outline);
  z.fe_side = polyline(fe_line);
  z.dem_side = polyline(dem_line);
  return z;
}

Band chain_band(const std::vector<Segment>& fe_chain, const std::vector<Segment>& dem_chain,
                const std::string& where) {
  Band z;
  z.fe_side = fe_chain;
  z.dem_side = dem_chain;
  auto f = chain_points(fe_chain, where), g = chain_points(dem_chain, where);
  // Walk back along the DEM chain from the end nearest the FE chain's last point.
  if ((g.back() - f.back()).norm() < (g.front() - f.back()).norm())
    std::reverse(g.begin(), g.end());
  z.outline = f;
  z.outline.insert(z.outline.end(), g.begin(), g.end());
  return z;
}

void check_zone(const BridgingZone& z) {
  if (!(z.w_min > 0 && z.w_min < 0.5))
    throw InputError(z.where + ".w_min = " + core::fmt(z.w_min) +
                     ": the mass-weight floor must be in (0, 0.5): the masses of the zone are "
                     "weighted by max(alpha, w_min), alpha in [0, 1]");
  if (!(z.dem_margin >= 0) || !std::isfinite(z.dem_margin))
    throw InputError(z.where + ": dem_margin = " + core::fmt(z.dem_margin) +
                     ", must be finite and >= 0 (m)");
  if (z.bands.empty()) throw InputError(z.where + ": the zone has no band");
  for (std::size_t k = 0; k < z.bands.size(); ++k) {
    const Band& b = z.bands[k];
    std::string w = z.where;
    if (z.bands.size() > 1) w.append(".bands[").append(std::to_string(k)).append("]");
    if (b.outline.size() < 3) throw InputError(w + ": the zone outline needs 3 or more points");
    if (b.fe_side.empty() || b.dem_side.empty())
      throw InputError(w + ": the zone needs an FE side and a DEM side");
    double area = 0;
    for (std::size_t i = 0, j = b.outline.size() - 1; i < b.outline.size(); j = i++)
      area += b.outline[j].x() * b.outline[i].y() - b.outline[i].x() * b.outline[j].y();
    if (!(std::abs(area) > 0)) throw InputError(w + ": the zone outline has no area");
  }
}

}  // namespace fdem::bridging
