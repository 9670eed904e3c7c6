// The 10 x rule's check (support/measured.hpp) fails where the rule is broken.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include "support/measured.hpp"

TEST(Measured, PassesWithinTheBoundAndTenTimesTheMeasurement) {
  EXPECT_MEASURED(3e-9, 1e-8, 1.2e-9);
  EXPECT_NEAR_MEASURED(1.0 + 2e-7, 1.0, 1e-6, 2e-7);
  EXPECT_NEAR_MEASURED(1.0 - 2e-7, 1.0, 1e-6, 2e-7);  // either sign
}

TEST(Measured, FailsABoundLooserThanTenTimesTheMeasurement) {
  EXPECT_NONFATAL_FAILURE(EXPECT_MEASURED(1e-9, 1e-6, 1e-9), "at most 10 x");
}

TEST(Measured, FailsAnErrorBeyondTheBound) {
  EXPECT_NONFATAL_FAILURE(EXPECT_MEASURED(2e-8, 1e-8, 1.2e-9), "exceeds");
  EXPECT_NONFATAL_FAILURE(EXPECT_NEAR_MEASURED(1.1, 1.0, 0.05, 0.01), "exceeds");
}

TEST(Measured, FailsWithoutAStatedMeasurement) {
  EXPECT_NONFATAL_FAILURE(EXPECT_MEASURED(1e-9, 1e-8, 0.0), "state a positive measured figure");
}

TEST(Measured, FailsAStaleMeasurement) {
  EXPECT_NONFATAL_FAILURE(EXPECT_MEASURED(1.8e-13, 1e-8, 1.2e-9), "stale");
  EXPECT_MEASURED(0.0, 1e-15, 1e-16);  // an exact zero is never stale
}
