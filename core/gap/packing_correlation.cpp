#include "gap/packing_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shearbox
{
PackingCorrelation packing_correlation(const std::vector<std::vector<FeatureValues>>& by_stress_seed,
                                       const std::vector<FeatureValues>& mean, const FeatureValues& scatter)
{
  const auto& specs = feature_specs();
  const std::size_t nf = specs.size();
  PackingCorrelation out;
  out.matrix = Eigen::MatrixXd::Identity(Eigen::Index(nf), Eigen::Index(nf));
  std::vector<std::size_t> fitted;
  for (std::size_t k = 0; k < nf; ++k)
    if (specs[k].fitted && k < scatter.size() && scatter[k] > 0.0)
      fitted.push_back(k);
  // The departures in units of the scatter, one row per packing and stress that gave every
  // fitted feature (a row with a gap would bias the pairs it leaves out).
  std::vector<Eigen::VectorXd> rows;
  for (std::size_t i = 0; i < by_stress_seed.size() && i < mean.size(); ++i)
    for (const FeatureValues& seed : by_stress_seed[i])
    {
      Eigen::VectorXd x(Eigen::Index(fitted.size()));
      bool complete = true;
      for (std::size_t a = 0; a < fitted.size(); ++a)
      {
        const std::size_t k = fitted[a];
        const double d = k < seed.size() ? (seed[k] - mean[i][k]) / scatter[k]
                                          : std::numeric_limits<double>::quiet_NaN();
        complete = complete && std::isfinite(d);
        x[Eigen::Index(a)] = d;
      }
      if (complete)
        rows.push_back(std::move(x));
    }
  const std::size_t n = rows.size(), m = fitted.size();
  out.samples = n;
  if (n < 4 || m < 2)
    return out;
  // Standardised to unit variance about zero (the rows are departures from their stress' mean).
  Eigen::VectorXd sd = Eigen::VectorXd::Zero(Eigen::Index(m));
  for (const Eigen::VectorXd& x : rows)
    sd += x.cwiseProduct(x);
  sd = (sd / double(n)).cwiseSqrt();
  if (sd.minCoeff() <= 0.0)
    return out;
  for (Eigen::VectorXd& x : rows)
    x = x.cwiseQuotient(sd);
  // Schaefer & Strimmer: w_kij = x_ki x_kj, r_ij = mean_k w_kij, Var(r_ij) from the spread of
  // the w_kij, and lambda = sum Var(r_ij) / sum r_ij^2 over i != j, clamped to [0, 1].
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(Eigen::Index(m), Eigen::Index(m));
  for (const Eigen::VectorXd& z : rows)
    r += z * z.transpose();
  r /= double(n);
  Eigen::MatrixXd spread = Eigen::MatrixXd::Zero(Eigen::Index(m), Eigen::Index(m));
  for (const Eigen::VectorXd& z : rows)
    spread += (z * z.transpose() - r).cwiseAbs2();
  const Eigen::MatrixXd variance = spread * (double(n) / std::pow(double(n - 1), 3));
  double sum_variance = 0.0, sum_square = 0.0;
  for (Eigen::Index a = 0; a < Eigen::Index(m); ++a)
    for (Eigen::Index b = 0; b < Eigen::Index(m); ++b)
      if (a != b)
      {
        sum_variance += variance(a, b);
        sum_square += r(a, b) * r(a, b);
      }
  out.shrinkage = sum_square > 0.0 ? std::clamp(sum_variance / sum_square, 0.0, 1.0) : 1.0;
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < m; ++b)
      if (a != b)
        out.matrix(Eigen::Index(fitted[a]), Eigen::Index(fitted[b])) =
          (1.0 - out.shrinkage) * r(Eigen::Index(a), Eigen::Index(b));
  return out;
}
} // namespace shearbox
