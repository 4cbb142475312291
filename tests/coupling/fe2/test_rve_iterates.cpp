// Cheaper Newton iterates of the RVE material (docs/theory.md §6, "Iterates and
// confirmations", eq. 6.8):
//  - where an iterate's solve starts: the converged state, the last iterate (a warm start,
//    only when it continues the last strain and never for a confirmation), or the
//    continuation of a loose solve at the same increment (a confirmation); the warm
//    increment takes the last iterate's cell exactly to (I + dH) h0;
//  - a loose iterate is inexact (predicted()); its confirmation continues its relaxation
//    and gives the tight solve from the converged state: the same DEM steps in all, the
//    same stress to the round-off of rebuilding the RVE;
//  - a warm iterate is inexact and close to the fresh solve; its confirmation is the fresh
//    tight solve, bit for bit; an unloading iterate is solved from the converged state;
//  - a commit without confirmation commits the exact solve.
#include <gtest/gtest.h>
#include <omp.h>

#include "coupling/fe2/rve_iterate_start.hpp"
#include "coupling/fe2/rve_material.hpp"
#include "fe2_test_util.hpp"
#include "fem/mesh_generators.hpp"

using namespace fdem;
using namespace fdem::fe2;
using namespace fdem::fem;

namespace {
struct OnePoint {
  std::shared_ptr<RveMaterial> mat;
  std::unique_ptr<FeModel> model;
  std::vector<MaterialState> states;
  using WS = RveMaterialOptions::WarmStart;
  explicit OnePoint(double iterate_tolerance = 0, WS warm = WS::Off) {
    RveMaterialOptions o;
    o.model = fe2test::packing_model();
    o.solve.tol_unbalanced = 1e-4;
    o.iterate_tolerance = iterate_tolerance;
    o.warm_start = warm;
    mat = std::make_shared<RveMaterial>(fe2test::packing_snapshot(), o);
    RectangleSpec rs;
    rs.type = ElementType::Q4;
    rs.lx = rs.ly = 0.01;
    rs.nx = rs.ny = 1;
    model = std::make_unique<FeModel>(rectangle_mesh(rs), Integration::Full,
                                      std::vector<std::shared_ptr<const Material>>{mat});
    states.assign(model->n_points(), MaterialState{});
    mat->attach(*model, states);
  }
  // update() of Gauss point 0, with the exact flag.
  MaterialResponse update(const Mat2& dH, MaterialState& t, bool exact = false) {
    mat->set_exact(exact);
    auto r = mat->update(dH, states[0], t, true);
    mat->set_exact(false);
    return r;
  }
};

Mat2 increment() {
  Mat2 dH;
  dH << 3e-5, 1e-5, 0.0, -1e-4;
  return dH;
}
}  // namespace

TEST(Fe2IterateStart, ChoosesTheStartAndTheWarmIncrementIsExact) {
  const Mat2 dH = increment();
  LastIterate none;
  EXPECT_EQ(iterate_start(none, dH, false, true), IterateStart::Converged);
  const LastIterate warm{true, false, false, dH};
  EXPECT_EQ(iterate_start(warm, 1.2 * dH, false, true), IterateStart::LastIterate);
  EXPECT_EQ(iterate_start(warm, 1.2 * dH, false, false), IterateStart::Converged);
  EXPECT_EQ(iterate_start(warm, 0.8 * dH, false, true), IterateStart::Converged);  // unloads
  EXPECT_EQ(iterate_start(warm, 1.2 * dH, true, true), IterateStart::Converged);   // exact
  const LastIterate loose{true, true, true, dH};
  EXPECT_EQ(iterate_start(loose, dH, true, true), IterateStart::Continue);
  EXPECT_EQ(iterate_start(loose, 1.2 * dH, true, true), IterateStart::Converged);
  EXPECT_EQ(iterate_start(LastIterate{true, true, false, dH}, dH, true, true),
            IterateStart::Converged);  // a tight solve is reused, never continued
  Mat2 dH2;
  dH2 << 5e-5, -2e-5, 1e-5, -1.3e-4;
  const Mat2 d = increment_from(dH, dH2);
  const Mat2 I = Mat2::Identity();
  EXPECT_LT(((I + d) * (I + dH) - (I + dH2)).norm(), 1e-15);
}

TEST(Fe2Iterates, LooseIterateIsConfirmedByContinuingItsRelaxation) {
  omp_set_num_threads(1);
  const Mat2 dH = increment();
  OnePoint tight, loose(1e-2);
  MaterialState tt, tl;
  const auto rt = tight.update(dH, tt);
  ASSERT_TRUE(rt.ok);
  EXPECT_FALSE(tight.mat->predicted());
  const auto rl = loose.update(dH, tl);
  ASSERT_TRUE(rl.ok);
  EXPECT_TRUE(loose.mat->predicted());  // inexact: Newton confirms before accepting
  EXPECT_LT(loose.mat->dem_steps(), tight.mat->dem_steps());
  const auto rc = loose.update(dH, tl, true);
  ASSERT_TRUE(rc.ok);
  EXPECT_FALSE(loose.mat->predicted());
  EXPECT_EQ(loose.mat->continued_solves(), 1);
  EXPECT_EQ(loose.mat->solves(), 2);
  // The loose relaxation is a prefix of the tight one.
  EXPECT_EQ(loose.mat->dem_steps(), tight.mat->dem_steps());
  EXPECT_LT((rc.stress - rt.stress).norm(), 1e-6 * rt.stress.norm());
  EXPECT_LE(loose.mat->converged_info(0).unbalanced, 1e-4);
  // A confirmed point is reused by a second exact call.
  loose.update(dH, tl, true);
  EXPECT_EQ(loose.mat->solves(), 2);
}

TEST(Fe2Iterates, WarmIterateIsCloseAndItsConfirmationIsTheFreshSolve) {
  omp_set_num_threads(1);
  const Mat2 dH = increment();
  OnePoint fresh, warm(0, OnePoint::WS::Iterates);
  MaterialState tf, tw;
  ASSERT_TRUE(fresh.update(1.2 * dH, tf).ok);
  ASSERT_TRUE(warm.update(dH, tw).ok);
  EXPECT_FALSE(warm.mat->predicted());  // a first iterate is a fresh tight solve
  const auto r2 = warm.update(1.2 * dH, tw);
  ASSERT_TRUE(r2.ok);
  EXPECT_EQ(warm.mat->warm_solves(), 1);
  EXPECT_TRUE(warm.mat->predicted());
  const Vec3 ds = tf.stress.head<3>() - warm.states[0].stress.head<3>();
  EXPECT_LT((r2.stress - tf.stress.head<3>()).norm(), 0.05 * ds.norm());
  const auto rc = warm.update(1.2 * dH, tw, true);
  EXPECT_EQ(rc.stress, tf.stress.head<3>());  // the fresh solve, bit for bit
  EXPECT_FALSE(warm.mat->predicted());
  // An iterate that unloads starts from the converged state.
  warm.update(0.5 * dH, tw);
  EXPECT_EQ(warm.mat->warm_solves(), 1);
}

TEST(Fe2Iterates, CommitWithoutConfirmationCommitsTheExactSolve) {
  omp_set_num_threads(1);
  const Mat2 dH = increment();
  OnePoint tight, warm(1e-2, OnePoint::WS::Iterates);
  MaterialState tt, tw;
  tight.update(dH, tt);
  tight.mat->commit(tt, tight.states[0]);
  warm.update(0.9 * dH, tw);
  warm.update(dH, tw);
  EXPECT_EQ(warm.mat->warm_solves(), 1);
  warm.mat->commit(tw, warm.states[0]);
  EXPECT_EQ(warm.states[0].stress, tight.states[0].stress);
  EXPECT_FALSE(warm.mat->predicted());
}

TEST(Fe2Iterates, PathModeKeepsTheWarmStateAndContinuesItsLooseRelaxation) {
  omp_set_num_threads(1);
  const Mat2 dH = increment();
  OnePoint tight_path(0, OnePoint::WS::Path), loose_path(1e-2, OnePoint::WS::Path);
  MaterialState t1, t2;
  tight_path.update(dH, t1);
  const auto r1 = tight_path.update(1.2 * dH, t1);
  EXPECT_EQ(tight_path.mat->warm_solves(), 1);
  EXPECT_FALSE(tight_path.mat->predicted());  // a tight warm iterate is exact in path mode
  tight_path.mat->commit(t1, tight_path.states[0]);
  EXPECT_EQ(tight_path.states[0].stress.head<3>(), r1.stress);
  loose_path.update(dH, t2);
  loose_path.update(1.2 * dH, t2);
  EXPECT_TRUE(loose_path.mat->predicted());
  const auto rc = loose_path.update(1.2 * dH, t2, true);
  ASSERT_TRUE(rc.ok);
  EXPECT_EQ(loose_path.mat->continued_solves(), 1);  // the warm state relaxed on
  EXPECT_FALSE(loose_path.mat->predicted());
  loose_path.mat->commit(t2, loose_path.states[0]);
  EXPECT_LE(loose_path.mat->converged_info(0).unbalanced, 1e-4);
}
