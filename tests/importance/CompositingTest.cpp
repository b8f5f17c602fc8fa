#include <cmath>

#include <gtest/gtest.h>

#include "../../importance/src/Sparseness.h"
#include "idv/core/Errors.h"
#include "idv/importance/Compositing.h"
#include "idv/importance/TransferFunction.h"

namespace idv::importance {
namespace {

TEST(Compositing, OpacityCorrectionComposesAcrossStepLengths) {
  // Two half steps give the opacity of one full step: (1 - a')^2 = 1 - a.
  for (float a : {0.0f, 0.1f, 0.5f, 0.9f, 0.999f}) {
    const float half = correctOpacity(a, 0.5f, 1.0f);
    EXPECT_NEAR(1.0f - (1.0f - half) * (1.0f - half), a, 1e-5f) << a;
  }
  EXPECT_EQ(correctOpacity(1.0f, 0.1f, 1.0f), 1.0f);  // fully opaque stays opaque
  EXPECT_EQ(correctOpacity(0.0f, 4.0f, 1.0f), 0.0f);  // fully transparent stays transparent
  EXPECT_EQ(correctOpacity(1.7f, 1.0f, 1.0f), 1.0f);  // clamped, never above 1
  EXPECT_EQ(correctOpacity(-0.2f, 1.0f, 1.0f), 0.0f);
}

TEST(Compositing, FrontToBackMatchesTheClosedForm) {
  // Eq. 3.2: sum C a prod (1 - a_j).
  Rgba acc{};
  const float alphas[] = {0.2f, 0.5f, 0.1f};
  const float colours[] = {1.0f, 0.5f, 0.25f};
  float expected = 0.0f;
  float transmit = 1.0f;
  for (int i = 0; i < 3; ++i) {
    compositeBehind(acc, {colours[i] * alphas[i], 0, 0, alphas[i]});
    expected += colours[i] * alphas[i] * transmit;
    transmit *= 1.0f - alphas[i];
  }
  EXPECT_NEAR(acc.r, expected, 1e-6f);
  EXPECT_NEAR(acc.a, 1.0f - transmit, 1e-6f);
}

TEST(TransferFunction, InterpolatesClampsAndRejectsBadPoints) {
  const TransferFunction tf({{100, 1, 0, 0, 0.0}, {0, 0, 0, 1, 1.0}});  // unsorted on purpose
  EXPECT_NEAR(tf.evaluate(50).opacity, 0.5, 1e-12);
  EXPECT_NEAR(tf.evaluate(-10).b, 1.0, 1e-12);
  EXPECT_NEAR(tf.evaluate(500).r, 1.0, 1e-12);
  EXPECT_THROW(TransferFunction({{0, 1, 1, 1, 1.5}}), InputError);
  EXPECT_THROW(TransferFunction({{std::nan(""), 1, 1, 1, 0.5}}), InputError);
  const TfTable table(tf, 0, 100, 0.5f);
  EXPECT_NEAR(table.at(0).a, correctOpacity(1.0f, 0.5f, 1.0f), 1e-6f);
  EXPECT_NEAR(table.maxOpacity(60, 100), table.at(60).a, 1e-3f);
  EXPECT_EQ(table.maxOpacity(100, 100), 0.0f);
  EXPECT_TRUE(TransferFunction::constant(1, 1, 1, 0.0).transparentEverywhere());
}

TEST(TransferFunction, TheTablesReferenceOpacityIsTheOneTheSampleWouldCompute) {
  // Each entry's opacity per reference length, from the table, gives the sparseness scaling
  // the same bits as computing it from the sample (DvrKernel.h takes the table's): over a ramp
  // with transparent and opaque ends, at a step shorter and one longer than the reference.
  const TransferFunction tf({{-1000, 1, 0.5, 0.2, 0.0}, {0, 1, 1, 1, 0.3}, {500, 1, 1, 1, 1.0}});
  for (const float step : {0.7f, 1.6f}) {
    const TfTable table(tf, -1024, 3071, step);
    EXPECT_EQ(table.stepMm(), step);
    EXPECT_EQ(table.stepOverReference(), step / table.referenceMm());
    for (std::size_t i = 0; i < 4096; i += 7) {
      const Rgba e = table.entry(i);
      for (const float S : {0.0f, 0.02f, 0.5f, 0.999f}) {
        Rgba viaTable = e;
        Rgba direct = e;
        detail::scaleFromReferenceOpacity(viaTable, S, table.referenceOpacity(i),
                                          table.stepOverReference());
        detail::scaleReferenceOpacity(direct, S, step / table.referenceMm());
        ASSERT_EQ(viaTable.a, direct.a) << "entry " << i << " S " << S;
        ASSERT_EQ(viaTable.r, direct.r) << "entry " << i << " S " << S;
      }
    }
    // The reference opacity undoes the step's correction: the transfer function's own.
    EXPECT_NEAR(table.referenceOpacity(table.index(0.0f)), 0.3f, 1e-4f);
    EXPECT_EQ(table.referenceOpacity(table.index(-1024.0f)), 0.0f);
  }
}

}  // namespace
}  // namespace idv::importance
