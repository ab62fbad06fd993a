// ComputeGae on a hand-computed segment with a termination and a final truncation.
#include "framework/core/gae.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace srl {
namespace {

constexpr double kGamma = 0.9;
constexpr double kLambda = 0.8;  // gamma * lambda = 0.72

// Two episodes in one segment: steps 0-2 end in a termination at step 2, steps 3-5 are
// cut at step 5 (truncation) with bootstrap value 2.0. Bootstrap entries elsewhere are
// junk that must not be read.
struct Segment {
  std::vector<double> rewards{1.0, 0.5, -1.0, 2.0, 0.0, 1.5};
  std::vector<double> values{0.5, 0.4, 0.3, 1.0, 0.8, 0.6};
  std::vector<double> bootstrap{100.0, -100.0, 55.0, 77.0, -33.0, 2.0};
  std::vector<StepEnd> ends{StepEnd::kNone, StepEnd::kNone, StepEnd::kTerminated,
                            StepEnd::kNone, StepEnd::kNone, StepEnd::kTruncated};
  std::vector<double> advantages = std::vector<double>(6, -999.0);
  std::vector<double> targets = std::vector<double>(6, -999.0);

  void Run(double gamma = kGamma, double lambda = kLambda) {
    ComputeGae(rewards, values, bootstrap, ends, gamma, lambda, advantages, targets);
  }
};

// The hand computation (gamma = 0.9, gamma * lambda = 0.72):
//   t=5 (truncated, bootstrap 2.0): delta5 = 1.5 + 0.9*2.0 - 0.6 = 2.7;  A5 = 2.7
//   t=4: delta4 = 0.0 + 0.9*0.6 - 0.8 = -0.26;  A4 = -0.26 + 0.72*2.7   = 1.684
//   t=3: delta3 = 2.0 + 0.9*0.8 - 1.0 = 1.72;   A3 = 1.72  + 0.72*1.684 = 2.93248
//   t=2 (terminated): delta2 = -1.0 + 0.9*0 - 0.3 = -1.3;  A2 = -1.3 (nothing from t=3)
//   t=1: delta1 = 0.5 + 0.9*0.3 - 0.4 = 0.37;   A1 = 0.37  + 0.72*(-1.3)   = -0.566
//   t=0: delta0 = 1.0 + 0.9*0.4 - 0.5 = 0.86;   A0 = 0.86  + 0.72*(-0.566) = 0.45248
const std::vector<double> kExpectedAdvantages{0.45248, -0.566, -1.3, 2.93248, 1.684, 2.7};

TEST(GaeTest, HandComputedSegment) {
  Segment s;
  s.Run();
  for (int t = 0; t < 6; ++t) {
    EXPECT_NEAR(s.advantages[t], kExpectedAdvantages[t], 1e-12) << "step " << t;
    EXPECT_NEAR(s.targets[t], s.values[t] + kExpectedAdvantages[t], 1e-12) << "step " << t;
  }
  // the explicit target numbers too
  const std::vector<double> expected_targets{0.95248, -0.166, -1.0, 3.93248, 2.484, 3.3};
  for (int t = 0; t < 6; ++t) EXPECT_NEAR(s.targets[t], expected_targets[t], 1e-12) << "step " << t;
}

TEST(GaeTest, NoLeakAcrossTermination) {
  Segment a;
  a.Run();
  Segment b;
  // change everything after the termination at step 2
  b.rewards[3] = -50.0;
  b.rewards[4] = 9.0;
  b.rewards[5] = 3.0;
  b.values[3] = 40.0;  // V_3 would enter delta_2 if the termination were ignored
  b.values[4] = -7.0;
  b.bootstrap[5] = 11.0;
  b.Run();
  for (int t = 0; t < 3; ++t) EXPECT_EQ(a.advantages[t], b.advantages[t]) << "step " << t;
  for (int t = 3; t < 6; ++t) EXPECT_NE(a.advantages[t], b.advantages[t]) << "step " << t;

  // With the termination replaced by kNone the first episode does see the second one:
  // this is what the termination must prevent.
  Segment c;
  c.ends[2] = StepEnd::kNone;
  c.Run();
  // delta2 = -1.0 + 0.9*1.0 - 0.3 = -0.4; A2 = -0.4 + 0.72*2.93248 = 1.7113856
  EXPECT_NEAR(c.advantages[2], 1.7113856, 1e-12);
}

TEST(GaeTest, TruncationDiffersFromTerminationByGammaTimesBootstrap) {
  Segment truncated;
  truncated.Run();
  Segment terminated;
  terminated.ends[5] = StepEnd::kTerminated;
  terminated.Run();
  const double b = truncated.bootstrap[5];
  EXPECT_NEAR(truncated.advantages[5] - terminated.advantages[5], kGamma * b, 1e-12);
  // earlier steps of that episode see the difference discounted by gamma * lambda
  EXPECT_NEAR(truncated.advantages[4] - terminated.advantages[4], 0.72 * kGamma * b, 1e-12);
  EXPECT_NEAR(truncated.advantages[3] - terminated.advantages[3], 0.72 * 0.72 * kGamma * b, 1e-12);
  for (int t = 0; t < 3; ++t) EXPECT_EQ(truncated.advantages[t], terminated.advantages[t]) << t;
}

TEST(GaeTest, TruncationMidSegmentBootstrapsAndStopsTheRecursion) {
  Segment s;
  s.ends[2] = StepEnd::kTruncated;
  s.bootstrap[2] = 1.5;
  s.Run();
  // delta2 = -1.0 + 0.9*1.5 - 0.3 = 0.05; A2 = 0.05 (the next episode's A3 is not added)
  EXPECT_NEAR(s.advantages[2], 0.05, 1e-12);
  // A1 = 0.37 + 0.72*0.05 = 0.406; A0 = 0.86 + 0.72*0.406 = 1.15232
  EXPECT_NEAR(s.advantages[1], 0.406, 1e-12);
  EXPECT_NEAR(s.advantages[0], 1.15232, 1e-12);
  for (int t = 3; t < 6; ++t) EXPECT_NEAR(s.advantages[t], kExpectedAdvantages[t], 1e-12) << t;
}

TEST(GaeTest, LambdaOneAndZero) {
  // lambda = 0: A_t = delta_t (one-step TD errors)
  Segment s0;
  s0.Run(kGamma, 0.0);
  const std::vector<double> deltas{0.86, 0.37, -1.3, 1.72, -0.26, 2.7};
  for (int t = 0; t < 6; ++t) EXPECT_NEAR(s0.advantages[t], deltas[t], 1e-12) << t;
  // lambda = 1: A_t + V_t = discounted return to the episode's end (plus bootstrap)
  Segment s1;
  s1.Run(kGamma, 1.0);
  // episode 1: G2 = -1.0; G1 = 0.5 + 0.9*(-1.0) = -0.4; G0 = 1.0 + 0.9*(-0.4) = 0.64
  // episode 2: G5 = 1.5 + 0.9*2.0 = 3.3; G4 = 0.0 + 0.9*3.3 = 2.97; G3 = 2.0 + 0.9*2.97 = 4.673
  const std::vector<double> returns{0.64, -0.4, -1.0, 4.673, 2.97, 3.3};
  for (int t = 0; t < 6; ++t) EXPECT_NEAR(s1.targets[t], returns[t], 1e-12) << t;
}

TEST(GaeTest, SegmentEndingWithNoneThrows) {
  Segment s;
  s.ends[5] = StepEnd::kNone;
  EXPECT_THROW(s.Run(), std::invalid_argument);
}

TEST(GaeTest, MismatchedSizesThrow) {
  const std::vector<double> r3{1, 2, 3}, r2{1, 2};
  const std::vector<StepEnd> e3{StepEnd::kNone, StepEnd::kNone, StepEnd::kTerminated};
  const std::vector<StepEnd> e2{StepEnd::kNone, StepEnd::kTerminated};
  std::vector<double> o3(3), o2(2), p3(3), p2(2);
  EXPECT_NO_THROW(ComputeGae(r3, r3, r3, e3, kGamma, kLambda, o3, p3));
  EXPECT_THROW(ComputeGae(r2, r3, r3, e3, kGamma, kLambda, o3, p3), std::invalid_argument);
  EXPECT_THROW(ComputeGae(r3, r2, r3, e3, kGamma, kLambda, o3, p3), std::invalid_argument);
  EXPECT_THROW(ComputeGae(r3, r3, r2, e3, kGamma, kLambda, o3, p3), std::invalid_argument);
  EXPECT_THROW(ComputeGae(r3, r3, r3, e2, kGamma, kLambda, o3, p3), std::invalid_argument);
  EXPECT_THROW(ComputeGae(r3, r3, r3, e3, kGamma, kLambda, o2, p3), std::invalid_argument);
  EXPECT_THROW(ComputeGae(r3, r3, r3, e3, kGamma, kLambda, o3, p2), std::invalid_argument);
}

TEST(GaeTest, EmptySegmentIsAccepted) {
  const std::vector<double> none;
  const std::vector<StepEnd> no_ends;
  std::vector<double> out, targets;
  EXPECT_NO_THROW(ComputeGae(none, none, none, no_ends, kGamma, kLambda, out, targets));
}

}  // namespace
}  // namespace srl
