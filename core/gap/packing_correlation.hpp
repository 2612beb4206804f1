#pragma once
// How the features of one packing depart from the model's mean together. A packing that is
// strong early is strong at its peak and dilates more too, so its departures on the nine features
// are not nine independent draws: counted as such, one strong packing looks like a large gap, and
// a re-fit of mu and mu_r, which moves the features along that same direction, takes it up
// without its cost being seen. The baseline's replicate packings measure the correlation; with
// few seeds it is shrunk towards independence by Schaefer and Strimmer's rule (2005: the intensity
// that minimises the estimate's expected error, from the samples' own variance).
#include "gap/curve_features.hpp"

#include <Eigen/Dense>

#include <vector>

namespace shearbox
{
struct PackingCorrelation
{
  Eigen::MatrixXd matrix; ///< features x features; the identity where nothing was measured
  double shrinkage = 1.0; ///< the weight of the identity in `matrix` (1: independent, nothing measured)
  std::size_t samples = 0; ///< packings x stresses that gave every fitted feature
};

/// From the baseline's features by stress and seed ([stress][seed]), their mean at each stress
/// and each feature's pooled scatter: the shrunk correlation of the fitted features' departures,
/// pooled over the stresses (within one stress only: across stresses a packing's departures are
/// hardly shared: docs/gap.md).
PackingCorrelation packing_correlation(const std::vector<std::vector<FeatureValues>>& by_stress_seed,
                                       const std::vector<FeatureValues>& mean, const FeatureValues& scatter);
} // namespace shearbox
