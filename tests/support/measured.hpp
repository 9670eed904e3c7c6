#pragma once
// The test rule "each tolerance at most 10 x what it measures, and the measurement
// stated in the test", mechanized:
//
//   EXPECT_MEASURED(error, bound, measured)
//     fails when |error| > bound (the check itself), when bound > 10 x measured (a
//     tolerance looser than the rule allows), or when the stated measurement is
//     stale (|error| now over 1000 x smaller, not exactly zero);
//   EXPECT_NEAR_MEASURED(actual, expected, bound, measured)
//     the same on |actual - expected|.
//
// `measured` is the figure written in the test (what the author saw). With
// ANTSERVO_RECORD_MEASURED=1 in the environment each check prints the error it
// sees beside the stated measurement, to update the figure when the code changes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace antservo::testing {

inline ::testing::AssertionResult measured_check(const char* error_text, const char* bound_text, const char* measured_text, double error,
                                                 double bound, double measured) {
  if (const char* rec = std::getenv("ANTSERVO_RECORD_MEASURED"); rec && std::string(rec) == "1")
    std::printf("[measured] %s = %.3g (stated %.3g, bound %.3g)\n", error_text, error, measured, bound);
  if (!(measured > 0.0) || !std::isfinite(measured))
    return ::testing::AssertionFailure() << measured_text << " = " << measured << ": state a positive measured figure";
  if (bound > 10.0 * measured * (1.0 + 1e-9))  // (10 x exactly passes, whatever the rounding)
    return ::testing::AssertionFailure() << "the bound " << bound_text << " = " << bound << " is " << bound / measured << " x the measured "
                                         << measured_text << " = " << measured << " (the rule: at most 10 x)";
  if (!(std::abs(error) <= bound))
    return ::testing::AssertionFailure() << error_text << " = " << error << " exceeds " << bound_text << " = " << bound << " (measured "
                                         << measured << ")";
  if (error != 0.0 && 1000.0 * std::abs(error) < measured)
    return ::testing::AssertionFailure() << "the stated measurement " << measured_text << " = " << measured << " is stale: " << error_text
                                         << " is now " << error << " (over 1000 x smaller); restate it and the bound";
  return ::testing::AssertionSuccess();
}

}  // namespace antservo::testing

#define EXPECT_MEASURED(error, bound, measured) \
  EXPECT_PRED_FORMAT3(::antservo::testing::measured_check, (error), (bound), (measured))
#define EXPECT_NEAR_MEASURED(actual, expected, bound, measured) \
  EXPECT_PRED_FORMAT3(::antservo::testing::measured_check, ((actual) - (expected)), (bound), (measured))
