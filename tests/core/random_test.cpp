#include "domo/core/random.hpp"

#include <gtest/gtest.h>

namespace domo {
namespace {

TEST(Rng, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal(), y = b.normal(), z = c.normal();
    EXPECT_EQ(x, y);
    differs |= (x != z);
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, UniformRangesAndMoments) {
  Rng r(1);
  double sum = 0;
  for (int i = 0; i < 20000; ++i) {
    const double u = r.uniform(2.0, 4.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 4.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 20000, 3.0, 0.02);
  for (int i = 0; i < 100; ++i) EXPECT_NEAR(r.unitVector().norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace domo
