// Latin-hypercube designs (calibration/calibrate/lhs.h).
#include "calibration/calibrate/lhs.h"

#include <gtest/gtest.h>

#include "seedbed/core/error.h"

namespace seedbed::calibration {
namespace {

TEST(LatinHypercube, OnePointPerStratumInEveryCoordinate) {
  for (int n : {1, 2, 7, 20}) {
    for (int d : {1, 3, 5}) {
      const Eigen::MatrixXd x = LatinHypercube(n, d, {.seed = 3});
      ASSERT_EQ(x.rows(), n);
      ASSERT_EQ(x.cols(), d);
      EXPECT_TRUE(IsLatinHypercube(x)) << n << " x " << d;
    }
  }
  Eigen::MatrixXd bad(2, 1);
  bad << 0.1, 0.2;  // both in the first of two strata
  EXPECT_FALSE(IsLatinHypercube(bad));
}

TEST(LatinHypercube, SameSeedSameDesign) {
  const Eigen::MatrixXd a = LatinHypercube(12, 4, {.seed = 7});
  const Eigen::MatrixXd b = LatinHypercube(12, 4, {.seed = 7});
  const Eigen::MatrixXd c = LatinHypercube(12, 4, {.seed = 8});
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(LatinHypercube, ExchangesImproveTheSmallestDistance) {
  double random_sum = 0, improved_sum = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const double random = MinDistance(LatinHypercube(15, 3, {.seed = seed, .exchanges = 0}));
    const double improved = MinDistance(LatinHypercube(15, 3, {.seed = seed}));
    EXPECT_GE(improved, random - 1e-12) << "seed " << seed;
    random_sum += random;
    improved_sum += improved;
  }
  EXPECT_GT(improved_sum, 1.3 * random_sum);
}

TEST(LatinHypercube, FillsTheGapsLeftByExistingPoints) {
  // Existing points crowd the lower-left corner; a new design keeps away from them.
  Eigen::MatrixXd existing(3, 2);
  existing << 0.05, 0.05, 0.15, 0.1, 0.1, 0.2;
  const Eigen::MatrixXd blind = LatinHypercube(6, 2, {.seed = 2});
  const Eigen::MatrixXd aware = LatinHypercube(6, 2, {.seed = 2}, existing);
  EXPECT_TRUE(IsLatinHypercube(aware));
  Eigen::MatrixXd none;
  EXPECT_GT(MinDistance(aware, existing), MinDistance(blind, existing));
  EXPECT_GT(MinDistance(aware, none), 0.1);
}

TEST(LatinHypercube, BadSizesAreErrors) {
  EXPECT_THROW(LatinHypercube(0, 2), Error);
  EXPECT_THROW(LatinHypercube(4, 0), Error);
  EXPECT_THROW(LatinHypercube(4, 2, {}, Eigen::MatrixXd::Zero(2, 3)), Error);
}

}  // namespace
}  // namespace seedbed::calibration
