#pragma once
// Where the RVE solve of a Newton iterate starts (docs/theory.md §6, "Iterates and
// confirmations", eq. 6.8). Only the converged state of a load step must be a solve from
// the converged state of the last step at the tight tolerance; the iterates before it only
// steer Newton, so they may be cheaper:
//  - Converged: from the converged state with the whole increment dH (the exact solve);
//  - LastIterate: from the point's last iterate of the step (at dH_last) with the rest of
//    the increment, (I + dH)(I + dH_last)^-1 - I, when it continues the last iterate's
//    strain (no unloading: a path that turns back would carry the hysteresis of the
//    overshoot into the iterate's stress);
//  - Continue: the last iterate was solved from the converged state at the same dH with a
//    looser tolerance: its relaxation goes on to the tight tolerance. The relaxation of a
//    solve is a prefix of that of the same solve at a tighter tolerance, so this is the
//    exact solve (to the round-off of rebuilding the RVE from its snapshot).
#include "core/types.hpp"

namespace fdem::fe2 {

enum class IterateStart { Converged, LastIterate, Continue };

// What is known of a Gauss point's last solve of the current load step.
struct LastIterate {
  bool valid = false;  // a solve of this step exists and succeeded
  bool fresh = false;  // it started from the converged state
  bool loose = false;  // it stopped at the iterate tolerance, not the tight one
  Mat2 dH = Mat2::Zero();
};

// The start of the solve of increment dH. exact: a confirmation (never warm); warm_start:
// RveMaterialOptions::warm_start; keep_path: a warm iterate is a state Newton may accept
// (WarmStart::Path), so its loose relaxation may be continued like a fresh one.
IterateStart iterate_start(const LastIterate& last, const Mat2& dH, bool exact, bool warm_start,
                           bool keep_path = false);

// The increment that takes the cell of the iterate at dH_last to the cell at dH:
// (I + dH) h0 = (I + d)(I + dH_last) h0.
Mat2 increment_from(const Mat2& dH_last, const Mat2& dH);

// True when the strain change E(dH) - E(dH_last) does not unload E(dH_last) (their
// Frobenius product is not negative).
bool continues(const Mat2& dH_last, const Mat2& dH);

}  // namespace fdem::fe2
