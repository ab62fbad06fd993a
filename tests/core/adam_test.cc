// Adam<double>: the first steps by hand (bias correction, epsilon placement) and
// minimization of a quadratic.
#include "framework/core/adam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace srl {
namespace {

TEST(AdamTest, FirstTwoStepsByHand) {
  Adam<double> adam(2);  // beta1 0.9, beta2 0.999, epsilon 1e-8
  EXPECT_EQ(adam.size(), 2);
  EXPECT_EQ(adam.steps(), 0);
  std::vector<double> p{1.0, -2.0};
  const double lr = 0.1;

  // Step 1, g = (0.5, -1.0):
  //   m = 0.1 g = (0.05, -0.1); v = 0.001 g^2 = (0.00025, 0.001)
  //   m_hat = m / (1 - 0.9) = g; v_hat = v / (1 - 0.999) = g^2
  //   p -= 0.1 * g / (|g| + 1e-8)
  const std::vector<double> g1{0.5, -1.0};
  adam.Step(p.data(), g1.data(), lr);
  EXPECT_EQ(adam.steps(), 1);
  EXPECT_NEAR(adam.first_moment()[0], 0.05, 1e-15);
  EXPECT_NEAR(adam.first_moment()[1], -0.1, 1e-15);
  EXPECT_NEAR(adam.second_moment()[0], 0.00025, 1e-17);
  EXPECT_NEAR(adam.second_moment()[1], 0.001, 1e-17);
  EXPECT_NEAR(p[0], 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-14);
  EXPECT_NEAR(p[1], -2.0 + 0.1 * 1.0 / (1.0 + 1e-8), 1e-14);
  EXPECT_NEAR(p[0], 0.900000002, 1e-14);
  EXPECT_NEAR(p[1], -1.900000001, 1e-14);

  // Step 2, g = (0.2, 0.3):
  //   m = 0.9 (0.05, -0.1) + 0.1 (0.2, 0.3) = (0.065, -0.06)
  //   v = 0.999 (0.00025, 0.001) + 0.001 (0.04, 0.09) = (0.00028975, 0.001089)
  //   corrections: 1 - 0.9^2 = 0.19, 1 - 0.999^2 = 0.001999
  //   p -= 0.1 * (m / 0.19) / (sqrt(v / 0.001999) + 1e-8)
  const std::vector<double> g2{0.2, 0.3};
  adam.Step(p.data(), g2.data(), lr);
  EXPECT_EQ(adam.steps(), 2);
  EXPECT_NEAR(adam.first_moment()[0], 0.065, 1e-15);
  EXPECT_NEAR(adam.first_moment()[1], -0.06, 1e-15);
  EXPECT_NEAR(adam.second_moment()[0], 0.00028975, 1e-17);
  EXPECT_NEAR(adam.second_moment()[1], 0.001089, 1e-17);
  const double p0 = 0.900000002 - 0.1 * (0.065 / 0.19) / (std::sqrt(0.00028975 / 0.001999) + 1e-8);
  const double p1 = -1.900000001 - 0.1 * (-0.06 / 0.19) / (std::sqrt(0.001089 / 0.001999) + 1e-8);
  EXPECT_NEAR(p[0], p0, 1e-12);
  EXPECT_NEAR(p[1], p1, 1e-12);
  EXPECT_NEAR(p[0], 0.8101424839029282, 1e-12);
  EXPECT_NEAR(p[1], -1.8572151424292265, 1e-12);
}

// A large epsilon makes its placement visible: it is added to sqrt(v_hat), after the
// bias correction, and the custom betas are used.
TEST(AdamTest, EpsilonAndBetasAreApplied) {
  Adam<double> adam(1, /*beta1=*/0.5, /*beta2=*/0.75, /*epsilon=*/0.1);
  std::vector<double> p{0.0};
  const std::vector<double> g{2.0};
  adam.Step(p.data(), &g[0], 1.0);
  // m = 0.5*2 = 1, m_hat = 1/0.5 = 2; v = 0.25*4 = 1, v_hat = 1/0.25 = 4; step = 2/(2+0.1)
  EXPECT_NEAR(p[0], -2.0 / 2.1, 1e-14);
  adam.Step(p.data(), &g[0], 1.0);
  // m = 0.5*1 + 0.5*2 = 1.5, m_hat = 1.5/0.75 = 2; v = 0.75*1 + 0.25*4 = 1.75,
  // v_hat = 1.75/(1 - 0.5625) = 4; step again 2/2.1
  EXPECT_NEAR(p[0], -4.0 / 2.1, 1e-14);
}

TEST(AdamTest, MinimizesAQuadratic) {
  // f(x) = 0.5 sum_i a_i (x_i - c_i)^2, badly conditioned
  const std::vector<double> a{1.0, 10.0, 100.0, 0.1};
  const std::vector<double> c{3.0, -1.0, 0.5, 2.0};
  std::vector<double> x{0.0, 0.0, 0.0, 0.0};
  auto f = [&] {
    double s = 0;
    for (size_t i = 0; i < x.size(); ++i) s += 0.5 * a[i] * (x[i] - c[i]) * (x[i] - c[i]);
    return s;
  };
  const double f0 = f();
  Adam<double> adam(4);
  std::vector<double> g(4);
  for (int step = 0; step < 5000; ++step) {
    for (size_t i = 0; i < x.size(); ++i) g[i] = a[i] * (x[i] - c[i]);
    adam.Step(x.data(), g.data(), step < 3000 ? 0.05 : 0.005);
  }
  EXPECT_LT(f(), 1e-6 * f0);
  for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], c[i], 1e-3) << "coordinate " << i;
}

TEST(AdamTest, RestoredStateContinuesIdentically) {
  Adam<double> a(3);
  std::vector<double> pa{0.1, 0.2, 0.3};
  auto grad = [](const std::vector<double>& p, int k) {
    return std::vector<double>{p[0] - k, 2 * p[1] + 1, std::sin(p[2] + k)};
  };
  for (int k = 0; k < 5; ++k) {
    const auto g = grad(pa, k);
    a.Step(pa.data(), g.data(), 0.01);
  }
  Adam<double> b(3);
  b.first_moment() = a.first_moment();
  b.second_moment() = a.second_moment();
  b.set_steps(a.steps());
  std::vector<double> pb = pa;
  for (int k = 5; k < 10; ++k) {
    const auto ga = grad(pa, k);
    a.Step(pa.data(), ga.data(), 0.01);
    const auto gb = grad(pb, k);
    b.Step(pb.data(), gb.data(), 0.01);
  }
  EXPECT_EQ(pa, pb);
  EXPECT_EQ(a.steps(), 10);

  // without the step count the bias correction differs, and so does the trajectory
  Adam<double> c(3);
  c.first_moment() = b.first_moment();
  c.second_moment() = b.second_moment();
  std::vector<double> pc = pb;
  const auto g = grad(pb, 10);
  b.Step(pb.data(), g.data(), 0.01);
  c.Step(pc.data(), g.data(), 0.01);
  EXPECT_NE(pb, pc);
}

}  // namespace
}  // namespace srl
