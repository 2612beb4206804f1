#include "gap/gap_fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace shearbox
{
namespace
{
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// Grid points per axis: fine for one parameter, coarser as the box grows in dimensions.
std::size_t grid_size(std::size_t dimensions)
{
  return dimensions == 1 ? 401 : dimensions == 2 ? 61 : 21;
}

/// Where x falls on feature k's points at one stress: the two points of the segment that holds it
/// (or the end segment to extrapolate from) and the weight of the second, t (1 - t on the first).
struct Segment
{
  std::size_t first = 0, second = 0;
  double t = 0.0;
  bool known = false; ///< fewer than two points: only the model itself gave the feature
};

Segment segment_of(const SignatureAxis& axis, double x, std::size_t stress, std::size_t k)
{
  std::vector<std::size_t> points; // the values at which this feature exists at this stress
  for (std::size_t i = 0; i < axis.values.size(); ++i)
    if (std::isfinite(axis.change[i][stress][k]) &&
        (points.empty() || axis.values[i] > axis.values[points.back()])) // no segment of zero width
      points.push_back(i);
  if (points.size() < 2)
    return {};
  x = std::clamp(x, axis.lower, axis.upper);
  std::size_t s = 0;
  while (s + 2 < points.size() && x > axis.values[points[s + 1]])
    ++s;
  const double x0 = axis.values[points[s]], x1 = axis.values[points[s + 1]];
  return {points[s], points[s + 1], (x - x0) / (x1 - x0), true};
}
} // namespace

FeatureValues SignatureAxis::at(double x, std::size_t stress) const
{
  const std::size_t features = change.front()[stress].size();
  FeatureValues out(features, nan);
  for (std::size_t k = 0; k < features; ++k)
    if (const Segment g = segment_of(*this, x, stress, k); g.known)
      out[k] = (1.0 - g.t) * change[g.first][stress][k] + g.t * change[g.second][stress][k];
  return out;
}

FeatureValues SignatureAxis::variance_at(double x, std::size_t stress) const
{
  const std::size_t features = change.front()[stress].size();
  FeatureValues out(features, 0.0);
  if (change_variance.empty())
    return out;
  for (std::size_t k = 0; k < features; ++k)
    if (const Segment g = segment_of(*this, x, stress, k); g.known)
      out[k] = (1.0 - g.t) * (1.0 - g.t) * change_variance[g.first][stress][k] +
               g.t * g.t * change_variance[g.second][stress][k];
  return out;
}

FeatureValues SignatureAxis::scatter_excess_at(double x, std::size_t stress) const
{
  const std::size_t features = change.front()[stress].size();
  FeatureValues out(features, 0.0);
  if (scatter_excess.empty())
    return out;
  for (std::size_t k = 0; k < features; ++k)
    if (const Segment g = segment_of(*this, x, stress, k); g.known)
    {
      const double t = std::clamp(g.t, 0.0, 1.0);
      out[k] = (1.0 - t) * scatter_excess[g.first][k] + t * scatter_excess[g.second][k];
    }
  return out;
}

namespace
{
/// One observation's residual and variances at theta: what both deviances are made of.
struct Residual
{
  double r = 0.0;         ///< lab - model - change(theta)
  double sigma2 = 1.0;    ///< its variance at the model's value (reading and packing)
  double signature = 0.0; ///< v(theta): the predicted change's own variance, independent
  double excess = 0.0;    ///< w e(theta): how much more the lab's packing scatters at theta
};

/// At most one observation per feature at a stress: the blocks live on the stack (a fit
/// evaluates the deviance thousands of times).
constexpr int block_max = 16;
using BlockMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, block_max, block_max>;
using BlockVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, block_max, 1>;

/// The Gaussian deviance of the observations `block` (one stress) whose packing parts are
/// correlated: r' S^-1 r + ln det S - ln det S0.
double correlated_deviance(const std::vector<Observation>& observations, const std::vector<Residual>& res,
                           const std::vector<std::size_t>& block)
{
  if (block.size() > std::size_t(block_max))
    throw std::logic_error("more observations at one stress than there are features");
  const Eigen::MatrixXd& rho = observations[block.front()].correlation->matrix;
  const auto m = Eigen::Index(block.size());
  BlockMatrix with(m, m), without(m, m);
  BlockVector r(m), pack(m), pack0(m);
  bool widened = false; // a(theta) > 0 somewhere: S differs from S0
  for (Eigen::Index p = 0; p < m; ++p)
  {
    const Residual& x = res[block[std::size_t(p)]];
    r[p] = x.r;
    pack0[p] = std::max(0.0, x.sigma2 - observations[block[std::size_t(p)]].reading_variance);
    pack[p] = pack0[p] + x.excess;
    widened = widened || x.signature > 0.0 || x.excess > 0.0;
  }
  for (Eigen::Index p = 0; p < m; ++p)
  {
    const Residual& x = res[block[std::size_t(p)]];
    with(p, p) = x.sigma2 + x.signature + x.excess;
    without(p, p) = x.sigma2;
    for (Eigen::Index q = 0; q < p; ++q)
    {
      const double c = rho(Eigen::Index(observations[block[std::size_t(p)]].feature),
                           Eigen::Index(observations[block[std::size_t(q)]].feature));
      with(p, q) = with(q, p) = c * std::sqrt(pack[p] * pack[q]);
      without(p, q) = without(q, p) = c * std::sqrt(pack0[p] * pack0[q]);
    }
  }
  const Eigen::LLT<BlockMatrix> s(with);
  if (s.info() != Eigen::Success) // cannot happen for a shrunk correlation
    return std::numeric_limits<double>::infinity();
  const double chi2 = s.matrixL().solve(r).squaredNorm();
  if (!widened)
    return chi2;
  const Eigen::LLT<BlockMatrix> s0(without);
  if (s0.info() != Eigen::Success)
    return std::numeric_limits<double>::infinity();
  return chi2 + 2.0 * (s.matrixLLT().diagonal().array().log().sum() - s0.matrixLLT().diagonal().array().log().sum());
}
} // namespace

double gap_chi2(const std::vector<const SignatureAxis*>& axes, const std::vector<double>& theta,
                const std::vector<Observation>& observations, double* stress_part, double* dilation_part)
{
  const auto& specs = feature_specs();
  // Changes and their variances per stress, computed once per stress for all its observations.
  std::vector<FeatureValues> change, variance, excess;
  std::vector<bool> have;
  std::vector<Residual> res;
  res.reserve(observations.size());
  for (const Observation& o : observations)
  {
    if (o.stress >= change.size())
    {
      change.resize(o.stress + 1);
      variance.resize(o.stress + 1);
      excess.resize(o.stress + 1);
      have.resize(o.stress + 1, false);
    }
    if (!have[o.stress])
    {
      FeatureValues sum(specs.size(), 0.0), var(specs.size(), 0.0), more(specs.size(), 0.0);
      for (std::size_t a = 0; a < axes.size(); ++a)
      {
        const FeatureValues d = axes[a]->at(theta[a], o.stress);
        const FeatureValues v = axes[a]->variance_at(theta[a], o.stress);
        const FeatureValues e = axes[a]->scatter_excess_at(theta[a], o.stress);
        for (std::size_t k = 0; k < sum.size(); ++k)
        {
          sum[k] += d[k];
          var[k] += v[k];
          more[k] += e[k];
        }
      }
      change[o.stress] = std::move(sum);
      variance[o.stress] = std::move(var);
      excess[o.stress] = std::move(more);
      have[o.stress] = true;
    }
    double d = change[o.stress][o.feature];
    if (!std::isfinite(d))
      d = 0.0; // a probe that did not give this feature: no change measured, none predicted
    const double v = std::isfinite(variance[o.stress][o.feature]) ? variance[o.stress][o.feature] : 0.0;
    const double e = std::isfinite(excess[o.stress][o.feature]) ? excess[o.stress][o.feature] : 0.0;
    res.push_back({o.lab - o.model - d, o.sigma * o.sigma, v, o.packing_weight * e});
  }

  if (observations.empty() || !observations.front().correlation)
  {
    double total = 0.0;
    for (std::size_t j = 0; j < observations.size(); ++j)
    {
      const Residual& x = res[j];
      const double a = x.signature + x.excess;
      const double term = x.r * x.r / (x.sigma2 + a) + std::log1p(a / x.sigma2);
      total += term;
      const FeatureCurve curve = specs[observations[j].feature].curve;
      if (curve == FeatureCurve::Stress && stress_part)
        *stress_part += term;
      if (curve == FeatureCurve::Dilation && dilation_part)
        *dilation_part += term;
    }
    return total;
  }

  // One draw per stress; each curve's part is that curve's features alone at each stress (their
  // marginal), so the parts need not add up to the whole.
  double total = 0.0;
  for (std::size_t stress = 0; stress < change.size(); ++stress)
  {
    std::vector<std::size_t> all, stress_curve, dilation_curve;
    for (std::size_t j = 0; j < observations.size(); ++j)
      if (observations[j].stress == stress)
      {
        all.push_back(j);
        (specs[observations[j].feature].curve == FeatureCurve::Stress ? stress_curve : dilation_curve).push_back(j);
      }
    if (all.empty())
      continue;
    total += correlated_deviance(observations, res, all);
    if (stress_part && !stress_curve.empty())
      *stress_part += correlated_deviance(observations, res, stress_curve);
    if (dilation_part && !dilation_curve.empty())
      *dilation_part += correlated_deviance(observations, res, dilation_curve);
  }
  return total;
}

CandidateFit fit_candidate(const std::string& name, const std::vector<std::string>& members,
                           const std::vector<const SignatureAxis*>& axes,
                           const std::vector<Observation>& observations)
{
  const std::size_t dims = axes.size();
  CandidateFit fit;
  fit.name = name;
  fit.members = members;
  fit.observations = observations.size();
  for (const SignatureAxis* a : axes)
    fit.keys.push_back(a->key);

  const auto chi2 = [&](const std::vector<double>& t) { return gap_chi2(axes, t, observations); };

  // A grid over the box, then a pattern search from its best point with steps that halve.
  const std::size_t n = grid_size(dims);
  std::vector<double> best(dims), point(dims);
  for (std::size_t a = 0; a < dims; ++a)
    best[a] = axes[a]->off;
  double best_chi2 = chi2(best);
  std::vector<std::size_t> index(dims, 0);
  while (true)
  {
    for (std::size_t a = 0; a < dims; ++a)
      point[a] = axes[a]->lower + (axes[a]->upper - axes[a]->lower) * double(index[a]) / double(n - 1);
    const double c = chi2(point);
    if (c < best_chi2)
    {
      best_chi2 = c;
      best = point;
    }
    std::size_t a = 0;
    while (a < dims && ++index[a] == n)
      index[a++] = 0;
    if (a == dims)
      break;
  }
  std::vector<double> step(dims);
  for (std::size_t a = 0; a < dims; ++a)
    step[a] = (axes[a]->upper - axes[a]->lower) / double(n - 1);
  for (int round = 0; round < 40; ++round)
  {
    bool moved = false;
    for (std::size_t a = 0; a < dims; ++a)
      for (double sign : {-1.0, 1.0})
      {
        point = best;
        point[a] = std::clamp(best[a] + sign * step[a], axes[a]->lower, axes[a]->upper);
        const double c = chi2(point);
        if (c < best_chi2 - 1e-12)
        {
          best_chi2 = c;
          best = point;
          moved = true;
        }
      }
    if (!moved)
      for (double& s : step)
        s *= 0.5;
  }
  fit.values = best;
  fit.chi2 = gap_chi2(axes, best, observations, &fit.chi2_stress, &fit.chi2_dilation);
  fit.bic = fit.chi2 + double(dims) * std::log(double(std::max<std::size_t>(observations.size(), 1)));

  // Standard deviations from the curvature: chi2 ~ chi2_min + d^T H d / 2 gives cov = 2 H^-1.
  Eigen::MatrixXd hessian(dims, dims);
  std::vector<double> h(dims);
  for (std::size_t a = 0; a < dims; ++a)
    h[a] = 0.01 * (axes[a]->upper - axes[a]->lower);
  const auto shifted = [&](std::size_t a, double da, std::size_t b, double db) {
    std::vector<double> t = best;
    t[a] += da;
    t[b] += db;
    return chi2(t);
  };
  for (std::size_t a = 0; a < dims; ++a)
    for (std::size_t b = a; b < dims; ++b)
    {
      const double v = (shifted(a, h[a], b, h[b]) - shifted(a, h[a], b, -h[b]) - shifted(a, -h[a], b, h[b]) +
                        shifted(a, -h[a], b, -h[b])) /
                       (4.0 * h[a] * h[b]);
      hessian(Eigen::Index(a), Eigen::Index(b)) = hessian(Eigen::Index(b), Eigen::Index(a)) = v;
    }
  fit.sd.assign(dims, nan);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(hessian);
  if (eigen.info() == Eigen::Success && eigen.eigenvalues().minCoeff() > 1e-12 * std::max(1.0, eigen.eigenvalues().maxCoeff()))
  {
    const Eigen::MatrixXd covariance = 2.0 * hessian.inverse();
    for (std::size_t a = 0; a < dims; ++a)
      fit.sd[a] = std::sqrt(covariance(Eigen::Index(a), Eigen::Index(a)));
  }
  return fit;
}

CandidateFit fit_nested_candidate(const std::string& name, const std::vector<std::string>& members,
                                  const std::vector<const SignatureAxis*>& axes,
                                  const std::vector<Observation>& observations, std::size_t always)
{
  always = std::min(always, axes.size());
  const std::size_t optional = axes.size() - always;
  std::optional<CandidateFit> best;
  for (std::size_t subset = 1; subset < (std::size_t(1) << optional); ++subset)
  {
    std::vector<const SignatureAxis*> some(axes.begin(), axes.begin() + std::ptrdiff_t(always));
    for (std::size_t a = 0; a < optional; ++a)
      if (subset & (std::size_t(1) << a))
        some.push_back(axes[always + a]);
    CandidateFit fit = fit_candidate(name, members, some, observations);
    // On a tie the fewer parameters win.
    if (!best || fit.bic < best->bic - 1e-9 || (fit.bic <= best->bic + 1e-9 && fit.keys.size() < best->keys.size()))
      best = std::move(fit);
  }
  return best ? *best : fit_candidate(name, members, axes, observations);
}
} // namespace shearbox
