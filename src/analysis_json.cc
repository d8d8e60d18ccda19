#include "src/analysis_json.h"

#include <cmath>

namespace granforce {

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(); }

Json to_json(const ExponentEstimate& e, double ci_level, double clt) {
  return Json{{"value", number_or_null(e.value)},
              {"ci_low", e.has_interval ? number_or_null(e.ci_low) : Json()},
              {"ci_high", e.has_interval ? number_or_null(e.ci_high) : Json()},
              {"unbounded", e.has_interval && !(std::isfinite(e.ci_low) && std::isfinite(e.ci_high))},
              {"model_stderr", number_or_null(e.model_stderr)},
              {"ci_level", ci_level},
              {"no_interval", e.has_interval ? Json() : Json(e.no_interval)},
              {"clt", clt},
              {"least_squares",
               {{"stderr", number_or_null(e.lsq_stderr)},
                {"ci_low", number_or_null(e.lsq_ci_low)},
                {"ci_high", number_or_null(e.lsq_ci_high)},
                {"note", "Student t over the radius grid; nested cells make it too narrow"}}}};
}

namespace {
Json to_json(const NullStatistic& s) {
  return Json{{"observed", number_or_null(s.observed)},
              {"p_value", number_or_null(s.p_value)},
              {"mean", number_or_null(s.mean)},
              {"sd", number_or_null(s.sd)}};
}
}  // namespace

Json to_json(const NullTest& t) {
  return Json{{"model", t.model},       {"description", t.description}, {"realisations", t.realisations},
              {"failed", t.failed},     {"n_delta", to_json(t.n_delta)}, {"sigma_r", to_json(t.sigma_r)}};
}

Json to_json(const RadiusStatistics& r) {
  return Json{{"r_star", r.r_star},
              {"cells", r.cells},
              {"mean_n", r.mean_n},
              {"var_n", r.var_n},
              {"mu_p", r.mu_p},
              {"sigma_p", r.sigma_p},
              {"delta_alpha", r.delta_alpha},
              {"delta_rel", r.delta_rel},
              {"sigma_rel", r.sigma_rel},
              {"clt_sigma_rel", r.clt_sigma_rel},
              {"clt_delta_rel", r.clt_delta_rel},
              {"fpc_sigma_rel", r.fpc_sigma_rel},
              {"covered_fraction", r.covered_fraction},
              {"compound_sigma_p", r.compound_sigma_p}};
}

Json analysis_results_json(const CellAnalysis& a, const AnalysisOptions& opt) {
  Json j;
  j["n_delta_exponent"] = to_json(a.n_delta, opt.ci_level, -2.0);
  j["sigma_r_exponent"] = to_json(a.sigma_r, opt.ci_level, -1.0);
  j["interval_method"] = a.interval_method.empty() ? Json() : Json(a.interval_method);
  j["interval_realisations"] = a.interval_realisations;
  j["fit"] = {{"law", "s: ln(δ_α/μ_P) on ln<n>, s = 1/slope; t: ln(σ_P/μ_P) on ln R* (src/power_law.h)"},
              {"n_min", a.n_min},
              {"r_star_from", number_or_null(a.fit_start_r_star)},
              {"points", a.fit_points}};
  j["cells"] = {{"estimator", to_string(opt.cells.cells)}, {"centres", a.centres}, {"used", a.cells_used}};
  j["covered_fraction"] = a.covered_fraction;
  j["warnings"] = a.warnings;
  Json nulls = Json::array();
  for (const auto& t : a.null_tests) nulls.push_back(to_json(t));
  j["null_tests"] = nulls;
  j["contacts"] = a.contacts;
  j["walls"] = a.walls;
  j["force_mean"] = a.force_mean;
  j["force_sigma"] = a.force_sigma;
  Json radii = Json::array();
  for (const auto& r : a.radii) radii.push_back(to_json(r));
  j["radii"] = radii;
  return j;
}

Json analysis_to_json(const std::vector<WallForceField>& walls, const std::vector<std::string>& names,
                      const AnalysisOptions& opt, const std::string& null, const CorrelationOptions& corr_opt,
                      const CellAnalysis& res, const std::vector<CorrelationBin>& corr) {
  Json j = summary_head("analyze");
  Json inputs = Json::array();
  for (size_t i = 0; i < walls.size(); ++i) {
    Json in = to_json(walls[i].provenance);
    in["file"] = names[i];
    in["contacts"] = walls[i].size();
    in["lx"] = walls[i].wall.lx;
    in["ly"] = walls[i].wall.ly;
    in["r_max"] = walls[i].wall.r_max;
    in["periodic"] = walls[i].wall.periodic;
    inputs.push_back(in);
  }
  j["inputs"] = inputs;
  j["options"] = {{"r_min", opt.cells.r_min}, {"r_max", opt.cells.r_max}, {"r_step", opt.cells.r_step},
                  {"alpha", opt.alpha}, {"cells", to_string(opt.cells.cells)}, {"n_min", opt.n_min},
                  {"bootstrap", opt.bootstrap}, {"null", null}, {"ensemble", opt.ensemble}, {"seed", opt.seed},
                  {"corr_bin", corr_opt.corr_bin}, {"corr_max", corr_opt.corr_max}};
  const Json results = analysis_results_json(res, opt);
  j.update(results);
  Json cj = Json::array();
  for (const auto& c : corr)
    cj.push_back({{"r_star", c.r_star}, {"pairs", c.pairs}, {"c", number_or_null(c.c)},
                  {"c_stderr", number_or_null(c.c_stderr)}});
  j["correlation"] = cj;
  return j;
}

namespace {
Json answer_json(const DesignAnswer& d) {  // null = beyond the grid, or no interval
  return Json{{"method", d.method},
              {"n", number_or_null(d.n)},
              {"n_low", number_or_null(d.n_low)},
              {"n_high", number_or_null(d.n_high)},
              {"r_star", number_or_null(d.r_star)},
              {"r_star_low", number_or_null(d.r_star_low)},
              {"r_star_high", number_or_null(d.r_star_high)},
              {"wall_fraction", number_or_null(d.wall_fraction)},
              {"note", d.note}};
}
}  // namespace

Json design_to_json(const Json& inputs, const DesignOptions& opt, const CellDesign& d) {
  Json j = summary_head("design-cell");
  j["inputs"] = inputs;
  j["options"] = {{"tolerance", opt.tolerance}, {"confidence", opt.confidence}, {"r_min", opt.cells.r_min},
                  {"r_max", opt.cells.r_max}, {"r_step", opt.cells.r_step}, {"cells", to_string(opt.cells.cells)},
                  {"bootstrap", opt.bootstrap}, {"n_min", opt.n_min}, {"max_wall_fraction", opt.max_wall_fraction},
                  {"seed", opt.seed}};
  j["answer"] = d.answer;
  j["direct"] = answer_json(d.direct);
  j["power_law"] = answer_json(d.power_law);
  j["power_law"]["exponent"] = {{"value", number_or_null(d.exponent)},
                                {"ci_low", number_or_null(d.exponent_low)},
                                {"ci_high", number_or_null(d.exponent_high)}};
  j["clt"] = answer_json(d.clt);
  j["force_cv"] = d.force_cv;
  j["interval_method"] = d.interval_method.empty() ? Json() : Json(d.interval_method);
  j["interval_realisations"] = d.realisations;
  j["cells_used"] = d.cells_used;
  j["warnings"] = d.warnings;
  return j;
}

}  // namespace granforce
