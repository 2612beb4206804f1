#pragma once
// The sim-to-real gap diagnosis (docs/gap.md): where the model departs from the lab, which
// unmodelled effect explains it (weighed against re-fitting the model's own parameters), and how
// far the gap shrinks when the model is re-run with that effect, judged on normal stresses the
// fit did not use.
#include "gap/curve_features.hpp"
#include "gap/gap_candidates.hpp"
#include "gap/gap_fit.hpp"
#include "gap/lab_dataset.hpp"
#include "measure/curve_point.hpp"
#include "study/study_runner.hpp"

#include <atomic>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace shearbox
{
/// A diagnosis stopped by its stop flag (Ctrl-C); running the same command again continues it.
class GapInterrupted : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct GapOptions
{
  std::filesystem::path lab;        ///< folder of test CSVs, or an envelope CSV
  std::filesystem::path model;      ///< model configuration (default: the x3 calibration)
  std::filesystem::path candidates; ///< default resources/gap/candidates.toml
  std::filesystem::path cache;      ///< signatures, one folder per model key
  std::filesystem::path out;        ///< this diagnosis' folder (the re-runs go to out/rerun)
  /// Replicate packings of the baseline. Eight: three seeds gave half the scatter of eight in
  /// the peak ratio and the late strength (docs/gap.md, "What counts as a gap").
  std::vector<std::int64_t> seeds{1, 2, 3, 4, 5, 6, 7, 8};
  std::size_t probe_seeds = 3; ///< the probes run on the first this many of them (0: all)
  double scale = 0.0;               ///< grain up-scaling of the model; 0: the model's own
  double max_shear = 0.008;         ///< m, the longest shear the model runs
  bool rerun = true;                ///< re-run the best candidate (false: the linearised answer only)
  bool rerun_held_out_only = false; ///< re-run at the held-out stresses only (no "after" figure elsewhere)
  /// Write the signature study and stop (GapDiagnosis::signature_dir says where), so that its
  /// cases can run elsewhere, e.g. as a cluster's batch array.
  bool prepare_only = false;
  int jobs = 1, threads = 1;
  const std::atomic<bool>* stop = nullptr;
  std::function<void(const std::string&)> on_message;      ///< a stage begins, a note
  std::function<void(const StudyProgress&)> on_progress;   ///< while simulations run
};

/// One feature at one normal stress, lab against model.
struct FeatureGap
{
  double normal_stress = 0.0; ///< Pa
  std::string name;
  double lab = 0.0, sim = 0.0, sigma = 0.0;
  bool fitted = false;      ///< not held out: the check's fit used it (the verdict's fit uses every stress)
  bool significant = false; ///< |lab - sim| > 2 sigma
  [[nodiscard]] double difference() const { return lab - sim; }
};

struct RankedEffect
{
  CandidateFit fit;
  double delta_bic = 0.0;          ///< BIC minus that of `recalibration` (< 0: better)
  double explained_fraction = 0.0; ///< 1 - chi2 / chi2 of the model as it is, on the fitted stresses
  double explained_stress = 0.0, explained_dilation = 0.0; ///< the same on each curve (NaN: no gap there)
};

/// How much larger than the estimated replicate variance s^2 the variance of a new packing's
/// departure from the model is, when s comes from `dof` degrees of freedom: a Student t's
/// nu / (nu - 2) (1.5 for three seeds at three stresses, 6 dof), and 3 at 3 dof or fewer, where
/// the t's variance is that or unbounded. A lab's packing is such a new one: at the Gaussian
/// of the estimate, a packing of the model's own parameters unseen by the signature was taken
/// for grain shape and a box gap (docs/gap.md).
double new_packing_variance_factor(std::size_t dof);

/// The axes of a candidate's members, in order, from `axes` (by candidate name).
std::vector<const SignatureAxis*> axes_of_members(const std::map<std::string, std::vector<SignatureAxis>>& axes,
                                                  const std::vector<std::string>& members);
/// Those of them whose keys `fit` fitted: the null candidate may have re-fitted one parameter only.
std::vector<const SignatureAxis*> axes_of_fitted(const std::map<std::string, std::vector<SignatureAxis>>& axes,
                                                 const CandidateFit& fit);

/// Every candidate of `names` and every pair of them fitted to the observations, best BIC first,
/// each with its BIC against that of `recalibration`. recalibration, alone or in a pair, is fitted
/// on the best subset of its parameters (fit_nested_candidate): a one-parameter effect is weighed
/// against a one-parameter re-fit where one suffices, not against a two-parameter one that pays
/// ln n more.
std::vector<RankedEffect> rank_candidates(const std::vector<std::string>& names,
                                          const std::map<std::string, std::vector<SignatureAxis>>& axes,
                                          const std::vector<Observation>& observations);

/// The BIC difference an effect must at least win by over a re-fit: strong evidence on Kass and
/// Raftery's (1995) scale.
inline constexpr double strong_evidence = 6.0;

/// The verdict among `ranked` (best BIC first): the first effect that beats the re-fit by
/// `margin` BIC units (verdict_margin) and is no worse than it on either curve, or null (the
/// re-fit suffices); a pair gives way to one of its effects alone that does as well within 2 BIC.
const RankedEffect* choose_verdict(const std::vector<RankedEffect>& ranked, const CandidateFit& recalibration,
                                   bool has_dilation, double margin = strong_evidence);

/// One draw of the null calibration: a seed of the model's own baseline diagnosed as if it were
/// the lab, against the mean of the other seeds. It has no effect and no reading noise, so any
/// effect it favours over the re-fit is what the packing alone makes of the signature.
struct OwnPackingDraw
{
  std::int64_t seed = 0;      ///< the packing seed (specimen.seed) taken for the lab
  /// The effect (or pair) the verdict's rule would name at a margin of zero; empty: none, the
  /// re-fit does as well as every effect
  std::string best;
  double delta_bic = 0.0;     ///< its BIC against the re-fit's (<= 0); NaN when none
};

/// The observations of seed `k` of `by_seed` ([stress][seed], NaN where a run failed) as the lab,
/// against the mean of the other seeds, for the fitted features: sigma^2 = factor * scatter^2 *
/// (1 + 1 / the other seeds), the comparison's variance for one packing with no reading noise.
/// Empty when seed k or all the others failed at every stress.
std::vector<Observation> own_packing_observations(const std::vector<std::vector<FeatureValues>>& by_seed,
                                                  std::size_t k, const FeatureValues& scatter,
                                                  const FeatureValues& factor);

/// Of a draw's observations, those of a (stress, feature) the lab's observations have too.
std::vector<Observation> only_where_the_lab_is(std::vector<Observation> draw, const std::vector<Observation>& lab);

/// The lab's tests at each of the diagnosis' stresses, each group of replicates (lab_stress_groups)
/// at the stress nearest its mean (one, never two), and the range compared there: the shortest of
/// its curves (replicates are read over one range, as the model is), at most `shear_distance`.
struct LabGroups
{
  std::vector<std::vector<const LabTest*>> tests;
  std::vector<double> range; ///< m
};
LabGroups group_lab_tests(const LabDataset& lab, const std::vector<double>& stresses, double shear_distance);

/// The margin an effect must beat the re-fit by: strong_evidence, or more where a packing of the
/// model itself favoured an effect by more.
double verdict_margin(const std::vector<OwnPackingDraw>& draws);

/// A note for each fitted value of `fit` (its parameters in the order of `axes`) that sits at the
/// end of its axis' range other than the effect-off end (there the fit is a bound, not an
/// estimate), or else beyond the axis' probes (there the signature is extrapolated).
std::vector<std::string> notes_on_range(const CandidateFit& fit, const std::vector<const SignatureAxis*>& axes);

/// What a verdict's text adds when its fit leaves the lab far from the model (chi2 above 4 a
/// feature: the typical residual beyond 2 sigma), `unexplained` features beyond 2 sigma: the
/// best of the candidates, not an explanation. Empty where the fit is close.
std::string beyond_the_candidates(const CandidateFit& fit, std::size_t unexplained);

/// tau = c + sigma_n tan(phi), least squares through the per-stress means (NaN with fewer than two).
struct Envelope
{
  double cohesion = 0.0; ///< Pa
  double friction_angle = 0.0; ///< degrees
};

/// Lab and model envelopes of the peak and of the residual.
struct GapEnvelopes
{
  Envelope lab_peak, model_peak, lab_residual, model_residual;
};

struct StressCurves
{
  double normal_stress = 0.0;
  std::vector<ShearCurve> lab;          ///< its tests (none for an envelope point)
  std::vector<CurvePoint> before, after; ///< the model as it is and re-run (same packing seed)
};

struct GapDiagnosis
{
  LabDataset lab;
  std::string model_file;
  double model_grain = 0.0, lab_grain = 0.0; ///< m, mean diameters as run and as in the lab
  double shear_distance = 0.0;                ///< m
  std::filesystem::path signature_dir;
  std::vector<double> stresses;   ///< Pa
  std::vector<bool> held_out;     ///< per stress
  std::size_t seeds = 0, probe_seeds = 0; ///< packings of the baseline, and of each probe
  std::vector<FeatureGap> features;       ///< lab against the model as it is (mean over the seeds)
  GapEnvelopes envelopes;
  std::vector<RankedEffect> effects;      ///< best first: the verdict, then by BIC
  std::vector<OwnPackingDraw> own_packing_draws; ///< the null calibration (one per baseline seed)
  double verdict_margin = 6.0;            ///< the BIC margin the verdict had to win by
  std::string verdict_at_usual_margin;    ///< the effect (or recalibration) the margin of 6 alone names
  std::vector<SignatureAxis> signature;   ///< each candidate parameter's measured changes
  FeatureValues scatter;                  ///< the model's replicate scatter of each feature (pooled)
  PackingCorrelation packing_correlation; ///< how a packing's features depart together at one stress
  /// The signature axes' run_sd come from the probes' own spread over seeds (else from the scatter).
  bool signature_noise_measured = false;
  std::string verdict;                    ///< an effect, a pair "a+b", "recalibration" or "none"
  std::string verdict_text;               ///< the verdict in a sentence
  /// The verdict's fit leaves the lab far from the model (beyond_the_candidates): no candidate
  /// explains it, and the verdict is the direction of the gap rather than its cause.
  bool beyond_candidates = false;
  std::vector<std::string> unexplained;   ///< features still significant after the best fit
  CandidateFit check_fit;                 ///< the verdict fitted without the held-out stresses (what is re-run)
  bool reran = false;
  std::vector<FeatureGap> held_out_before, held_out_after; ///< same packing seed, before and after
  /// RMS of (lab - sim) / sigma on the held-out stresses; after: NaN unless re-run
  double gap_before = std::numeric_limits<double>::quiet_NaN(), gap_after = std::numeric_limits<double>::quiet_NaN();
  std::vector<StressCurves> curves;
  std::vector<std::string> notes; ///< what the reader must know: scale, candidates left out, failures
  double wall_seconds = 0.0;
};

/// Runs (or reuses) the signature, fits, ranks, re-runs and judges. Throws ConfigError for bad
/// input (naming every problem), ResultsFileError for folders it cannot use, and SimulationError
/// when the model as it is cannot be run at some normal stress.
GapDiagnosis diagnose_gap(const GapOptions& options);

/// The default model: the reference calibration at x3 grains.
std::filesystem::path default_gap_model();
/// $SHEARBOX_CACHE/gap, else $XDG_CACHE_HOME/shearbox/gap, else ~/.cache/shearbox/gap.
std::filesystem::path default_gap_cache();
} // namespace shearbox
