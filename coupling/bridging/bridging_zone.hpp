#pragma once
// The bridging zone of a volume (Arlequin / bridging-domain) coupling (docs/theory.md §5): a
// band where an FE region and a DEM region overlap, and the energy weights across it.
// The band is a closed outline (a box, a polygon, or the strip between two FE edge sets)
// with two sides: the FE side, where the FE weight is highest, and the DEM side. A point x
// of the zone has the band coordinate
//   xi(x) = d_FE(x) / (d_FE(x) + d_DEM(x)) in [0, 1]                                  (5.3)
// (d: distance to the segments of each side) and the energy weights
//   alpha_DEM = s(xi),   alpha_FE = 1 - alpha_DEM                                      (5.4)
// with s(xi) = xi (linear) or 3 xi^2 - 2 xi^3 (cubic, smoothstep): they add up to 1
// everywhere and are continuous across both sides (each model's weight is 0 where its region
// ends), so a uniform stress passes the zone without a jump term. The masses take the same
// weights floored at w_min, max(alpha, w_min), so that no mass vanishes.
#include <array>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace fdem::bridging {

enum class WeightProfile { Linear, Cubic };

using Segment = std::array<Vec2, 2>;

// One band: a closed outline with its FE side and its DEM side.
struct Band {
  std::vector<Vec2> outline;               // closed polygon (last vertex joins the first)
  std::vector<Segment> fe_side, dem_side;  // the two sides of the band
  bool contains(const Vec2& x) const;      // inside the outline (or on it)
  double coordinate(const Vec2& x) const;  // xi of (5.3)
};

// The zone: one or more bands (e.g. both ends of a DEM region inside an FE region) with one
// weight profile.
struct BridgingZone {
  std::vector<Band> bands;
  WeightProfile profile = WeightProfile::Cubic;
  double w_min = 0.05;
  // Width (m) of a strip along the DEM side where alpha_DEM is already 1: xi of (5.3) with
  // d_DEM - dem_margin. At least the largest disk radius, it puts every contact point of the
  // disks outside the zone (within r of their centres) at weight 1, so that the affine
  // lattice balances them (no ghost force on them, docs/theory.md §5 "Patch test").
  double dem_margin = 0;
  std::string where = "$.bridging.zone";  // case-file path, named in error messages

  const Band* band_of(const Vec2& x) const;  // the first band holding x, or null
  bool contains(const Vec2& x) const { return band_of(x) != nullptr; }
  double dem_weight(const Vec2& x) const;  // (5.4) inside, 1 outside (DEM only)
  double fe_weight(const Vec2& x) const;   // (5.4) inside, 1 outside (FE only)
  double mass_weight(double alpha) const { return alpha > w_min ? alpha : w_min; }
};

// Which side of a box faces the FE region.
enum class BoxSide { Left, Right, Bottom, Top };

// A box [lo, hi] whose FE side is `fe_side` (the DEM side is the opposite one).
Band box_band(const Vec2& lo, const Vec2& hi, BoxSide fe_side);
// A polygon with the two sides given as polylines (each a list of points).
Band polygon_band(std::vector<Vec2> outline, const std::vector<Vec2>& fe_line,
                  const std::vector<Vec2>& dem_line);
// The band between two chains of segments (e.g. two FE edge sets): the outline runs along
// the FE chain and back along the DEM chain. Each chain must be connected.
Band chain_band(const std::vector<Segment>& fe_chain, const std::vector<Segment>& dem_chain,
                const std::string& where);

// Checks w_min in (0, 0.5) and the geometry; InputError naming zone.where.
void check_zone(const BridgingZone& zone);

}  // namespace fdem::bridging
