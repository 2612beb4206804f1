#include "gap/gap_json.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <sstream>

namespace shearbox
{
namespace
{
void put(toml::table& t, const std::string& key, double value)
{
  if (std::isfinite(value))
    t.insert_or_assign(key, value);
}

toml::array stresses_kpa(const GapDiagnosis& g, int which) // 0 all, 1 not held out, 2 held out
{
  toml::array a;
  for (std::size_t i = 0; i < g.stresses.size(); ++i)
    if (which == 0 || (which == 1) == !g.held_out[i])
      a.push_back(g.stresses[i] / 1e3);
  return a;
}

toml::array feature_list(const std::vector<FeatureGap>& features, double normal_stress)
{
  toml::array list;
  for (const FeatureGap& f : features)
  {
    if (f.normal_stress != normal_stress)
      continue;
    toml::table t{{"name", f.name}, {"unit", feature_specs()[feature_index(f.name)].unit},
                  {"significant", f.significant}};
    put(t, "lab", f.lab);
    put(t, "sim", f.sim);
    put(t, "difference", f.difference());
    put(t, "sigma", f.sigma);
    list.push_back(std::move(t));
  }
  return list;
}

toml::array per_stress(const GapDiagnosis& g, const std::vector<FeatureGap>& features, bool held_out_only)
{
  toml::array out;
  for (std::size_t i = 0; i < g.stresses.size(); ++i)
    if (!held_out_only || g.held_out[i])
      out.push_back(toml::table{{"normal_stress_kPa", g.stresses[i] / 1e3},
                                {"fitted", !g.held_out[i]},
                                {"features", feature_list(features, g.stresses[i])}});
  return out;
}

/// A fit's parameters and their standard deviations, by configuration key.
std::pair<toml::table, toml::table> fitted_values(const CandidateFit& fit)
{
  toml::table parameters, sd;
  for (std::size_t a = 0; a < fit.keys.size(); ++a)
  {
    put(parameters, fit.keys[a], fit.values[a]);
    put(sd, fit.keys[a], fit.sd[a]);
  }
  return {std::move(parameters), std::move(sd)};
}

toml::table envelope(const Envelope& e)
{
  toml::table t;
  put(t, "c_kPa", e.cohesion / 1e3);
  put(t, "phi_deg", e.friction_angle);
  return t;
}
} // namespace

std::string gap_json(const GapDiagnosis& g)
{
  toml::array effects;
  for (const RankedEffect& e : g.effects)
  {
    auto [parameters, sd] = fitted_values(e.fit);
    toml::array members;
    for (const auto& m : e.fit.members)
      members.push_back(m);
    toml::table t{{"name", e.fit.name},         {"members", std::move(members)},
                  {"parameters", std::move(parameters)}, {"parameter_sd", std::move(sd)},
                  {"chi2", e.fit.chi2},         {"bic", e.fit.bic},
                  {"delta_bic", e.delta_bic},   {"observations", std::int64_t(e.fit.observations)}};
    put(t, "explained_fraction", e.explained_fraction);
    put(t, "explained_stress", e.explained_stress);
    put(t, "explained_dilation", e.explained_dilation);
    effects.push_back(std::move(t));
  }
  // The measured signature: each probe's change of every feature at each stress.
  toml::array signature;
  for (const SignatureAxis& a : g.signature)
    for (std::size_t v = 0; v < a.values.size(); ++v)
    {
      if (a.values[v] == a.off)
        continue;
      toml::array per_stress_changes;
      for (std::size_t i = 0; i < g.stresses.size(); ++i)
      {
        toml::table change, change_sd;
        for (std::size_t k = 0; k < feature_specs().size(); ++k)
        {
          put(change, feature_specs()[k].name, a.change[v][i][k]);
          if (!a.change_variance.empty())
            put(change_sd, feature_specs()[k].name, std::sqrt(a.change_variance[v][i][k]));
        }
        per_stress_changes.push_back(toml::table{{"normal_stress_kPa", g.stresses[i] / 1e3}, {"change", std::move(change)},
                                                 {"change_sd", std::move(change_sd)}});
      }
      toml::table run_sd, scatter_excess_sd;
      for (std::size_t k = 0; k < a.run_sd.size(); ++k)
        put(run_sd, feature_specs()[k].name, a.run_sd[k]);
      if (!a.scatter_excess.empty())
        for (std::size_t k = 0; k < a.scatter_excess[v].size(); ++k)
          put(scatter_excess_sd, feature_specs()[k].name, std::sqrt(a.scatter_excess[v][k]));
      signature.push_back(toml::table{{"candidate", a.candidate}, {"key", a.key}, {"value", a.values[v]},
                                      {"off", a.off}, {"run_sd", std::move(run_sd)},
                                      {"scatter_excess_sd", std::move(scatter_excess_sd)},
                                      {"stresses", std::move(per_stress_changes)}});
    }
  toml::table scatter;
  for (std::size_t k = 0; k < g.scatter.size(); ++k)
    put(scatter, feature_specs()[k].name, g.scatter[k]);
  toml::table correlation{{"shrinkage", g.packing_correlation.shrinkage},
                          {"samples", std::int64_t(g.packing_correlation.samples)}};
  {
    toml::table matrix;
    const Eigen::MatrixXd& m = g.packing_correlation.matrix;
    for (std::size_t a = 0; a < feature_specs().size() && Eigen::Index(a) < m.rows(); ++a)
    {
      if (!feature_specs()[a].fitted)
        continue;
      toml::table row;
      for (std::size_t b = 0; b < feature_specs().size() && Eigen::Index(b) < m.cols(); ++b)
        if (feature_specs()[b].fitted)
          put(row, feature_specs()[b].name, m(Eigen::Index(a), Eigen::Index(b)));
      matrix.insert(feature_specs()[a].name, std::move(row));
    }
    correlation.insert("matrix", std::move(matrix));
  }
  toml::array own_packings;
  for (const OwnPackingDraw& d : g.own_packing_draws)
  {
    toml::table t{{"seed", d.seed}, {"best_effect", d.best}};
    put(t, "delta_bic", d.delta_bic);
    own_packings.push_back(std::move(t));
  }
  toml::array unexplained, notes;
  for (const auto& u : g.unexplained)
    unexplained.push_back(u);
  for (const auto& n : g.notes)
    notes.push_back(n);
  toml::table root{
    {"shearbox_version", SHEARBOX_VERSION},
    {"lab", g.lab.source.string()},
    {"envelope_only", g.lab.envelope_only},
    {"model", g.model_file},
    {"model_grain_mm", 1e3 * g.model_grain},

    {"shear_distance_mm", 1e3 * g.shear_distance},
    {"replicates", std::int64_t(g.seeds)},
    {"probe_replicates", std::int64_t(g.probe_seeds)},
    {"signature_noise_measured", g.signature_noise_measured},
    {"signature_folder", g.signature_dir.string()},
    {"normal_stresses_kPa", stresses_kpa(g, 0)},
    {"fitted_stresses_kPa", stresses_kpa(g, 0)},
    {"check_fitted_stresses_kPa", stresses_kpa(g, 1)},
    {"held_out_stresses_kPa", stresses_kpa(g, 2)},
    {"criterion", fmt::format("BIC = chi2 + k ln n over the fitted features at every normal stress (chi2 with the "
                              "signature's own variance v and the lab packing's scatter excess e at the fitted values, the "
                              "packing parts of the features at one stress correlated by packing_correlation: r' S^-1 r + "
                              "ln det S - ln det S0, which is the sum of r^2/(sigma^2+a) + ln(1+a/sigma^2), a = v + f e / "
                              "n_lab, where they are not); recalibration is the best by BIC "
                              "of re-fitting mu, mu_r or both; an effect is diagnosed when its BIC is below that of "
                              "recalibration by the verdict_margin ({:g}, or more where one of the model's own seeds "
                              "diagnosed as the lab favoured an effect by more: own_packing_draws) and it fits neither "
                              "curve worse",
                              strong_evidence)},
    {"verdict_margin", g.verdict_margin},
    {"verdict_at_usual_margin", g.verdict_at_usual_margin},
    {"own_packing_draws", std::move(own_packings)},
    {"features", per_stress(g, g.features, false)},
    {"envelopes", toml::table{{"lab_peak", envelope(g.envelopes.lab_peak)},
                              {"model_peak", envelope(g.envelopes.model_peak)},
                              {"lab_residual", envelope(g.envelopes.lab_residual)},
                              {"model_residual", envelope(g.envelopes.model_residual)}}},
    {"effects", std::move(effects)},
    {"signature", std::move(signature)},
    {"replicate_scatter", std::move(scatter)},
    {"packing_correlation", std::move(correlation)},
    {"verdict", g.verdict},
    {"verdict_text", g.verdict_text},
    {"beyond_candidates", g.beyond_candidates},
    {"unexplained", std::move(unexplained)},
    {"reran", g.reran},
    {"held_out_before", per_stress(g, g.held_out_before, true)},
    {"held_out_after", per_stress(g, g.held_out_after, true)},
    {"notes", std::move(notes)},
    {"wall_seconds", g.wall_seconds},
  };
  {
    auto [parameters, sd] = fitted_values(g.check_fit);
    toml::table check{{"parameters", std::move(parameters)}, {"parameter_sd", std::move(sd)}};
    put(check, "chi2", g.check_fit.chi2);
    root.insert("check_fit", std::move(check));
  }
  put(root, "lab_grain_mm", 1e3 * g.lab_grain); // left out where the lab does not give it
  put(root, "gap_before", g.gap_before);
  put(root, "gap_after", g.gap_after);
  std::ostringstream out;
  out << toml::json_formatter{root} << '\n';
  return out.str();
}
} // namespace shearbox
