#pragma once
// Fitting a candidate's parameters to the observed gap. Each parameter is an axis along which
// the signature gives the change of every feature at each normal stress, measured at the probes
// and interpolated piecewise linearly through the model's own value (extrapolated linearly to
// the axis' bounds); a candidate of several axes adds their changes. The probes are simulations
// too, so a change is known only to within its own variance v(theta), carried through the
// interpolation, and the lab is one packing of the model at theta, whose scatter there may exceed
// the model's own by e(theta) (measured at the probes). The fit minimises the Gaussian deviance
//   chi2 = sum over observations (r^2 / (sigma^2 + a) + ln(1 + a / sigma^2)),  r = lab - model - change(theta),
//   a = v(theta) + w e(theta)  (w: the observation's packing weight),
// (the plain chi2 where the signature is exact and packings scatter alike everywhere; the log term
// keeps a fit from seeking out the most uncertain stretch of an axis) over the bounded box (a grid,
// then a shrinking pattern search) and scores the result by the Bayesian information criterion
// BIC = chi2 + k ln n (k parameters, n observations). Where the observations carry the packings'
// correlation, the features at one stress are one Gaussian draw: chi2 = r' S^-1 r + ln det S -
// ln det S0, S the covariance with a(theta), S0 without (the same deviance when S is diagonal).
#include "gap/curve_features.hpp"
#include "gap/packing_correlation.hpp"

#include <memory>
#include <string>
#include <vector>

namespace shearbox
{
struct SignatureAxis
{
  std::string candidate; ///< the candidate it belongs to
  std::string key;       ///< its configuration key
  double off = 0.0, lower = 0.0, upper = 0.0;
  std::vector<double> values;                       ///< ascending, `off` among them
  std::vector<std::vector<FeatureValues>> change;   ///< [value][stress]: features minus the model's
  /// [value][stress]: the variance of each measured change (zero at `off`); empty: exact.
  std::vector<std::vector<FeatureValues>> change_variance;
  /// The standard deviation of one probe run's change from its seed's baseline (what the variances
  /// are made of: run_sd^2 / the runs averaged at a point); empty when not known.
  FeatureValues run_sd;
  /// [value]: how much more a packing scatters there than at the model's own value (the replicate
  /// variance of the probe runs' features, pooled over the stresses, less the baseline's; zero at
  /// `off` and never below zero); empty: not measured (one probe seed).
  std::vector<FeatureValues> scatter_excess;
  /// The change of every feature at stress index `stress` for the parameter at `x` (clamped to
  /// the bounds); NaN where a probe did not give the feature.
  [[nodiscard]] FeatureValues at(double x, std::size_t stress) const;
  /// The variance of at(x, stress), from the probes' variances and the interpolation's weights.
  [[nodiscard]] FeatureValues variance_at(double x, std::size_t stress) const;
  /// The scatter excess at x, linear between the points around it and held beyond the outermost
  /// probe (a variance is not extrapolated).
  [[nodiscard]] FeatureValues scatter_excess_at(double x, std::size_t stress) const;
};

/// One compared number: a feature at a normal stress.
struct Observation
{
  std::size_t stress = 0;  ///< index into the diagnosis' stresses
  std::size_t feature = 0; ///< index into feature_specs()
  double lab = 0.0, model = 0.0, sigma = 1.0;
  /// What one packing's variance adds to sigma^2 for this observation's lab (the Student t's
  /// factor over the lab's tests): the lab is a packing of the model at the fitted parameters, so
  /// where the signature shows packings scatter more than at the model's value, so may the lab.
  double packing_weight = 0.0;
  /// The part of sigma^2 that is the lab's reading noise, independent from feature to feature;
  /// the rest is packing scatter (the lab's and the model mean's), correlated between the
  /// features at one stress by `correlation` (none: independent, the plain deviance).
  double reading_variance = 0.0;
  std::shared_ptr<const PackingCorrelation> correlation = nullptr;
};

struct CandidateFit
{
  std::string name;                 ///< "cohesion", or "cohesion+density" for a pair
  std::vector<std::string> members; ///< the candidates it adds
  std::vector<std::string> keys;    ///< its parameters
  std::vector<double> values;       ///< fitted, one per key
  std::vector<double> sd;           ///< their standard deviations from the chi2 curvature (NaN: not identified)
  double chi2 = 0.0, chi2_stress = 0.0, chi2_dilation = 0.0;
  double bic = 0.0;
  std::size_t observations = 0;
};

/// chi2 of the observations with the axes at `theta`; the parts on each curve added to the
/// pointers when given.
double gap_chi2(const std::vector<const SignatureAxis*>& axes, const std::vector<double>& theta,
                const std::vector<Observation>& observations, double* stress_part = nullptr,
                double* dilation_part = nullptr);

/// The best parameters of the candidate made of `axes` for the observations.
CandidateFit fit_candidate(const std::string& name, const std::vector<std::string>& members,
                           const std::vector<const SignatureAxis*>& axes,
                           const std::vector<Observation>& observations);

/// The best, by BIC, of the candidate fitted with its first `always` axes and every non-empty
/// subset of the others (those left out stay at their `off` values); its keys are those fitted.
/// The null candidate is fitted so, alone and in a pair: a gap that one of the model's parameters
/// explains is a one-parameter re-fit, not a two-parameter one, and an effect of one parameter
/// must beat it on equal terms.
CandidateFit fit_nested_candidate(const std::string& name, const std::vector<std::string>& members,
                                  const std::vector<const SignatureAxis*>& axes,
                                  const std::vector<Observation>& observations, std::size_t always = 0);
} // namespace shearbox
