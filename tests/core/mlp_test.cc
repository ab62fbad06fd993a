// Mlp<double>: Forward against a naive evaluation of the documented parameter layout,
// Backward and Jvp against central finite differences, Initialize's bounds.
#include "framework/core/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "srl/sdk/rng.h"

namespace srl {
namespace {

using MlpD = Mlp<double>;
using Matrix = MlpD::Matrix;

Matrix RandomMatrix(Rng& rng, int rows, int cols, double scale = 1.0) {
  Matrix m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = scale * rng.Normal();
  return m;
}

std::vector<double> RandomParams(Rng& rng, int64_t n, double scale) {
  std::vector<double> p(n);
  for (double& v : p) v = scale * rng.Normal();
  return p;
}

// The documented layout, evaluated with plain loops: per layer W (out x in, column-major)
// then b; tanh after every layer but the last.
Matrix NaiveForward(const std::vector<int>& sizes, const std::vector<double>& p, const Matrix& x) {
  Matrix a = x;
  size_t offset = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    const int in = sizes[l], out = sizes[l + 1];
    Matrix next(out, a.cols());
    for (int j = 0; j < a.cols(); ++j) {
      for (int r = 0; r < out; ++r) {
        double z = p[offset + static_cast<size_t>(in) * out + r];  // bias
        for (int c = 0; c < in; ++c) z += p[offset + static_cast<size_t>(c) * out + r] * a(c, j);
        next(r, j) = l + 2 < sizes.size() ? std::tanh(z) : z;
      }
    }
    offset += static_cast<size_t>(in) * out + out;
    a = next;
  }
  return a;
}

// |a - b| within rel * max(|a|, |b|), with an absolute floor for values near zero.
bool Close(double a, double b, double rel, double abs_floor) {
  return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)) + abs_floor;
}

TEST(MlpTest, NumParamsMatchesLayout) {
  MlpD net({3, 5, 4, 2});
  EXPECT_EQ(net.num_params(), (3 * 5 + 5) + (5 * 4 + 4) + (4 * 2 + 2));
  EXPECT_EQ(net.input_dim(), 3);
  EXPECT_EQ(net.output_dim(), 2);
  EXPECT_THROW(MlpD({3}), std::invalid_argument);
  EXPECT_THROW(MlpD({3, 0, 2}), std::invalid_argument);
}

TEST(MlpTest, ForwardMatchesNaiveLayout) {
  const std::vector<int> sizes{3, 5, 4, 2};
  MlpD net(sizes);
  Rng rng(11);
  const std::vector<double> p = RandomParams(rng, net.num_params(), 0.7);
  const Matrix x = RandomMatrix(rng, 3, 7);
  MlpD::Workspace ws;
  const Matrix out = net.Forward(p.data(), x, ws);
  const Matrix expected = NaiveForward(sizes, p, x);
  ASSERT_EQ(out.rows(), 2);
  ASSERT_EQ(out.cols(), 7);
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(out(i, j), expected(i, j), 1e-12) << "output (" << i << ", " << j << ")";
}

class MlpGradientTest : public ::testing::TestWithParam<std::vector<int>> {};

TEST_P(MlpGradientTest, BackwardMatchesFiniteDifferences) {
  const std::vector<int> sizes = GetParam();
  MlpD net(sizes);
  Rng rng(1234);
  const int batch = 7;
  std::vector<double> p = RandomParams(rng, net.num_params(), 0.6);
  const Matrix x = RandomMatrix(rng, net.input_dim(), batch);
  const Matrix dout = RandomMatrix(rng, net.output_dim(), batch);

  MlpD::Workspace ws;
  auto loss = [&](const std::vector<double>& params) {
    MlpD::Workspace w;
    return (net.Forward(params.data(), x, w).array() * dout.array()).sum();
  };

  // Backward adds into grad: start from a known non-zero value and subtract it after.
  std::vector<double> grad(net.num_params());
  for (size_t i = 0; i < grad.size(); ++i) grad[i] = 0.25 * static_cast<double>(i % 5) - 0.5;
  const std::vector<double> initial = grad;
  net.Forward(p.data(), x, ws);
  net.Backward(p.data(), dout, ws, grad.data());

  const double h = 1e-5;
  int failures = 0;
  for (int64_t i = 0; i < net.num_params(); ++i) {
    const double saved = p[i];
    p[i] = saved + h;
    const double lp = loss(p);
    p[i] = saved - h;
    const double lm = loss(p);
    p[i] = saved;
    const double numeric = (lp - lm) / (2 * h);
    const double analytic = grad[i] - initial[i];
    const bool ok = Close(analytic, numeric, 1e-6, 1e-8);
    if (!ok) ++failures;
    EXPECT_TRUE(ok) << "parameter " << i << " of " << net.num_params() << ": analytic " << analytic << " numeric "
                    << numeric;
  }
  EXPECT_EQ(failures, 0);
}

TEST_P(MlpGradientTest, JvpMatchesFiniteDifferences) {
  const std::vector<int> sizes = GetParam();
  MlpD net(sizes);
  Rng rng(99);
  const int batch = 7;
  std::vector<double> p = RandomParams(rng, net.num_params(), 0.6);
  const std::vector<double> direction = RandomParams(rng, net.num_params(), 1.0);
  const Matrix x = RandomMatrix(rng, net.input_dim(), batch);

  MlpD::Workspace ws;
  net.Forward(p.data(), x, ws);
  Matrix jvp;
  net.Jvp(p.data(), direction.data(), ws, jvp);
  ASSERT_EQ(jvp.rows(), net.output_dim());
  ASSERT_EQ(jvp.cols(), batch);

  const double h = 1e-5;
  std::vector<double> plus(p), minus(p);
  for (size_t i = 0; i < p.size(); ++i) {
    plus[i] += h * direction[i];
    minus[i] -= h * direction[i];
  }
  MlpD::Workspace wp, wm;
  const Matrix numeric = (net.Forward(plus.data(), x, wp) - net.Forward(minus.data(), x, wm)) / (2 * h);
  for (int j = 0; j < batch; ++j) {
    for (int r = 0; r < net.output_dim(); ++r) {
      EXPECT_TRUE(Close(jvp(r, j), numeric(r, j), 1e-6, 1e-8))
          << "output (" << r << ", " << j << "): jvp " << jvp(r, j) << " numeric " << numeric(r, j);
    }
  }
}

// Jvp and Backward are adjoint: <dout, J v> == <J^T dout, v>.
TEST_P(MlpGradientTest, JvpIsAdjointOfBackward) {
  const std::vector<int> sizes = GetParam();
  MlpD net(sizes);
  Rng rng(5);
  const int batch = 7;
  const std::vector<double> p = RandomParams(rng, net.num_params(), 0.6);
  const std::vector<double> v = RandomParams(rng, net.num_params(), 1.0);
  const Matrix x = RandomMatrix(rng, net.input_dim(), batch);
  const Matrix dout = RandomMatrix(rng, net.output_dim(), batch);
  MlpD::Workspace ws;
  net.Forward(p.data(), x, ws);
  Matrix jv;
  net.Jvp(p.data(), v.data(), ws, jv);
  std::vector<double> g(net.num_params(), 0.0);
  net.Backward(p.data(), dout, ws, g.data());
  double lhs = (dout.array() * jv.array()).sum(), rhs = 0;
  for (size_t i = 0; i < v.size(); ++i) rhs += g[i] * v[i];
  EXPECT_NEAR(lhs, rhs, 1e-10 * std::max(1.0, std::abs(lhs)));
}

INSTANTIATE_TEST_SUITE_P(Shapes, MlpGradientTest,
                         ::testing::Values(std::vector<int>{3, 5, 4, 2}, std::vector<int>{4, 3},
                                           std::vector<int>{2, 6, 1}));

TEST(MlpTest, InitializeBounds) {
  const std::vector<int> sizes{3, 5, 4, 2};
  MlpD net(sizes);
  Rng rng(7);
  std::vector<double> p(net.num_params(), std::numeric_limits<double>::quiet_NaN());
  const double output_scale = 0.1;
  net.Initialize(rng, output_scale, p.data());

  size_t offset = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) {
    const int in = sizes[l], out = sizes[l + 1];
    const bool last = l + 2 == sizes.size();
    const double bound = (last ? output_scale : 1.0) / std::sqrt(static_cast<double>(in));
    double max_abs_w = 0;
    for (int64_t i = 0; i < int64_t{in} * out; ++i) {
      const double w = p[offset + i];
      ASSERT_TRUE(std::isfinite(w)) << "layer " << l << " weight " << i << " not written";
      EXPECT_LE(std::abs(w), bound) << "layer " << l << " weight " << i;
      max_abs_w = std::max(max_abs_w, std::abs(w));
    }
    // The weights use the range, not something far smaller (e.g. a wrong scale).
    EXPECT_GT(max_abs_w, 0.3 * bound) << "layer " << l;
    for (int i = 0; i < out; ++i) {
      const double b = p[offset + static_cast<size_t>(in) * out + i];
      ASSERT_TRUE(std::isfinite(b)) << "layer " << l << " bias " << i << " not written";
      if (last) {
        EXPECT_EQ(b, 0.0) << "output bias " << i;
      } else {
        EXPECT_LE(std::abs(b), 1.0 / std::sqrt(static_cast<double>(in))) << "layer " << l << " bias " << i;
      }
    }
    offset += static_cast<size_t>(in) * out + out;
  }
  EXPECT_EQ(offset, static_cast<size_t>(net.num_params()));
}

TEST(MlpTest, InitializeHiddenWeightsSpanTheirRange) {
  // Many draws from a wide layer: the extremes approach +-1/sqrt(in) and the mean is ~0.
  MlpD net({16, 64, 3});
  Rng rng(3);
  std::vector<double> p(net.num_params());
  net.Initialize(rng, 0.1, p.data());
  const double bound = 0.25;
  double lo = 0, hi = 0, sum = 0;
  for (int i = 0; i < 16 * 64; ++i) {
    lo = std::min(lo, p[i]);
    hi = std::max(hi, p[i]);
    sum += p[i];
  }
  EXPECT_LT(lo, -0.95 * bound);
  EXPECT_GT(hi, 0.95 * bound);
  EXPECT_LE(hi, bound);
  EXPECT_GE(lo, -bound);
  EXPECT_NEAR(sum / (16 * 64), 0.0, 0.02);
}

TEST(MlpTest, InitializeIsDeterministicPerSeed) {
  MlpD net({3, 5, 2});
  std::vector<double> a(net.num_params()), b(net.num_params()), c(net.num_params());
  Rng r1(42), r2(42), r3(43);
  net.Initialize(r1, 0.1, a.data());
  net.Initialize(r2, 0.1, b.data());
  net.Initialize(r3, 0.1, c.data());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace srl
