// Latin-hypercube designs on the unit cube [0, 1]^d, seeded and improved towards maximin
// distance: the space-filling designs of DEM runs in `seedbed calibrate` (docs/calibration.md).
//
// A design of n points has, in every coordinate, exactly one point in each of the n strata
// [k/n, (k+1)/n), at the stratum's centre (k + 1/2)/n. It starts from one random permutation per
// coordinate and is then improved by exchanges: swap the values of two points in one
// coordinate (which keeps the Latin property), judged by the Morris-Mitchell criterion
// phi_p = (sum over pairs d_ij^-p)^(1/p), which for large p orders designs as their smallest
// distance does, breaking ties by the next smallest. A swap that lowers phi_p is kept, and so is
// one that raises it by less than a threshold that falls to 0 over the exchanges (threshold
// accepting, after Jin, Chen and Sudjianto 2005), so that the search does not stall in the first
// local optimum; the result is the best design seen. Points of an
// earlier design (`existing`, e.g. the runs already made when refining) take part in the
// distances, so a new design fills the gaps they leave. Same seed, same design.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace seedbed::calibration {

struct LhsOptions {
  std::uint64_t seed = 1;
  int exchanges = 4000;  // exchanges tried after the random start
  double p = 30;         // exponent of phi_p
};

// n x d design in [0, 1]^d. `existing` (m x d, in the same unit cube, possibly empty) only enters
// the distances. Error if n < 1 or d < 1.
Eigen::MatrixXd LatinHypercube(int n, int d, const LhsOptions& options = {},
                               const Eigen::MatrixXd& existing = Eigen::MatrixXd());

// Smallest Euclidean distance between two rows of `a`, or between a row of `a` and a row of `b`
// (infinity when there is no pair).
double MinDistance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b = Eigen::MatrixXd());

// True if every column of `design` has exactly one value in each of the n strata.
bool IsLatinHypercube(const Eigen::MatrixXd& design);

}  // namespace seedbed::calibration
