#include "coupling/fe2/rve_iterate_start.hpp"

namespace fdem::fe2 {

IterateStart iterate_start(const LastIterate& last, const Mat2& dH, bool exact, bool warm_start,
                           bool keep_path) {
  if (!last.valid) return IterateStart::Converged;
  if (exact)
    return (last.fresh || keep_path) && last.loose && (last.dH.array() == dH.array()).all()
               ? IterateStart::Continue
               : IterateStart::Converged;
  return warm_start && continues(last.dH, dH) ? IterateStart::LastIterate : IterateStart::Converged;
}

Mat2 increment_from(const Mat2& dH_last, const Mat2& dH) {
  return (Mat2::Identity() + dH) * (Mat2::Identity() + dH_last).inverse() - Mat2::Identity();
}

bool continues(const Mat2& dH_last, const Mat2& dH) {
  const Mat2 e0 = 0.5 * (dH_last + dH_last.transpose());
  const Mat2 d = dH - dH_last;
  return (0.5 * (d + d.transpose())).cwiseProduct(e0).sum() >= 0;
}

}  // namespace fdem::fe2
