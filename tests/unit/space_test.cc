#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "spotter/error.h"
#include "spotter/space.h"

namespace spotter {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Space, BoxContainsInsideAndBoundsButNotOutsideNanOrWrongSize) {
  const Space box = Box(Eigen::Vector2d(-1, 0), Eigen::Vector2d(1, 2));
  EXPECT_TRUE(Contains(box, Eigen::Vector2d(0, 1)));
  EXPECT_TRUE(Contains(box, Eigen::Vector2d(-1, 2)));
  EXPECT_FALSE(Contains(box, Eigen::Vector2d(1.0001, 1)));
  EXPECT_FALSE(Contains(box, Eigen::Vector2d(std::nan(""), 1)));
  EXPECT_FALSE(Contains(box, Eigen::Vector3d(0, 1, 1)));
}

TEST(Space, DiscreteContainsIntegersInRangeOnly) {
  const Space d = Discrete(3, -1);
  EXPECT_TRUE(Contains(d, Eigen::VectorXd::Constant(1, -1)));
  EXPECT_TRUE(Contains(d, Eigen::VectorXd::Constant(1, 1)));
  EXPECT_FALSE(Contains(d, Eigen::VectorXd::Constant(1, 2)));
  EXPECT_FALSE(Contains(d, Eigen::VectorXd::Constant(1, 0.5)));
  EXPECT_FALSE(Contains(d, Eigen::VectorXd::Zero(2)));
}

TEST(Space, SamplesAreInsideSeededAndDifferBySeed) {
  const Space spaces[] = {
      Box(Eigen::Vector3d(-2, -kInf, 0), Eigen::Vector3d(2, kInf, kInf), Dtype::kFloat32),
      Box(Eigen::Vector2d(-kInf, 1), Eigen::Vector2d(0, 1)), Discrete(5)};
  for (const auto& space : spaces) {
    Rng a(11), b(11), c(12);
    bool differ = false;
    for (int i = 0; i < 1000; ++i) {
      const auto x = Sample(space, a);
      ASSERT_TRUE(Contains(space, x)) << Describe(space);
      ASSERT_EQ(x, Sample(space, b));
      differ = differ || x != Sample(space, c);
    }
    EXPECT_TRUE(differ) << Describe(space);
  }
}

TEST(Space, Float32SamplesAreFloatRepresentable) {
  const Space box =
      Box(Eigen::VectorXd::Constant(4, -0.3), Eigen::VectorXd::Constant(4, 0.3), Dtype::kFloat32);
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const auto x = Sample(box, rng);
    for (Eigen::Index j = 0; j < x.size(); ++j) EXPECT_EQ(x[j], static_cast<float>(x[j]));
  }
}

TEST(Space, DiscreteSamplesCoverEveryValue) {
  Rng rng(3);
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4000; ++i) ++counts[static_cast<int>(Sample(Discrete(4), rng)[0])];
  for (int c : counts) EXPECT_GT(c, 800);
}

TEST(Space, ClipAndDescribe) {
  const Space box = Box(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1), Dtype::kFloat32);
  Eigen::VectorXd v = Eigen::Vector2d(3, -0.5);
  Clip(box, v);
  EXPECT_EQ(v, Eigen::Vector2d(1, -0.5));
  EXPECT_EQ(Describe(box), "Box(low=[-1, -1], high=[1, 1], shape=(2,), float32)");
  EXPECT_EQ(Describe(Discrete(2)), "Discrete(2)");
  EXPECT_EQ(FlatSize(Discrete(7)), 1);
  EXPECT_EQ(FlatSize(box), 2);
}

TEST(Space, InvalidSpacesAreErrors) {
  EXPECT_THROW(Discrete(0), Error);
  EXPECT_THROW(Box(Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 0)), Error);
  EXPECT_THROW(Box(Eigen::Vector2d(0, 0), Eigen::Vector3d(0, 0, 0)), Error);
  try {
    Box(Eigen::VectorXd::Zero(6), Eigen::VectorXd::Ones(6), {2, 2}, Dtype::kFloat64);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("shape holds 4 entries but the bounds have 6"));
  }
}

TEST(Rng, SameSeedSameStreamAndStateRoundTrips) {
  Rng a(5), b(5);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.Next(), b.Next());
  a.Normal();
  const auto st = a.state();
  const double expected = a.Normal() + a.Uniform01();
  b.set_state(st);
  EXPECT_EQ(b.Normal() + b.Uniform01(), expected);
  EXPECT_NE(DeriveSeed(1, 0), DeriveSeed(1, 1));
  EXPECT_NE(DeriveSeed(1, 0), DeriveSeed(2, 0));
}

TEST(Rng, MomentsAreRight) {
  Rng rng(9);
  double sum = 0, sq = 0, usum = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sq += x * x;
    usum += rng.Uniform01();
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sq / n, 1.0, 0.01);
  EXPECT_NEAR(usum / n, 0.5, 0.005);
}

}  // namespace
}  // namespace spotter
