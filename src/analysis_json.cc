#include "src/analysis_json.h"

#include <cmath>

namespace granforce {

Json analysis_to_json(const std::vector<WallForceField>& walls, const std::vector<std::string>& names,
                      const AnalysisOptions& opt, const CorrelationOptions& corr_opt, const CellAnalysis& res,
                      const std::vector<CorrelationBin>& corr) {
  Json j = summary_head("analyze");
  Json inputs = Json::array();
  for (size_t i = 0; i < walls.size(); ++i) {
    Json in = to_json(walls[i].provenance);
    in["file"] = names[i];
    in["contacts"] = walls[i].size();
    in["lx"] = walls[i].wall.lx;
    in["ly"] = walls[i].wall.ly;
    in["r_max"] = walls[i].wall.r_max;
    inputs.push_back(in);
  }
  j["inputs"] = inputs;
  j["options"] = {{"r_min", opt.cells.r_min}, {"r_max", opt.cells.r_max}, {"r_step", opt.cells.r_step},
                  {"alpha", opt.alpha}, {"cells", to_string(opt.cells.cells)}, {"bootstrap", opt.bootstrap},
                  {"seed", opt.seed}, {"corr_bin", corr_opt.corr_bin}, {"corr_max", corr_opt.corr_max}};
  auto expo = [&](const ExponentEstimate& e, double clt) {
    return Json{{"value", e.value}, {"ci_low", e.ci_low}, {"ci_high", e.ci_high},
                {"bootstrap_stderr", e.boot_stderr}, {"ci_level", opt.ci_level}, {"clt", clt},
                {"least_squares", {{"stderr", e.lsq_stderr}, {"ci_low", e.lsq_ci_low}, {"ci_high", e.lsq_ci_high},
                                   {"note", "Student t over the radius grid; nested cells make it too narrow"}}}};
  };
  j["n_delta_exponent"] = expo(res.n_delta, -2.0);
  j["sigma_r_exponent"] = expo(res.sigma_r, -1.0);
  j["interval"] = {{"method", "percentile bootstrap"}, {"fit", "power law, least squares in log space (src/power_law.h)"},
                   {"resampling", res.resampling},
                   {"units", res.resampling_units}, {"resamples", res.resamples}};
  j["centres"] = res.centres;
  j["contacts"] = res.contacts;
  j["force_mean"] = res.force_mean;
  j["force_sigma"] = res.force_sigma;
  Json radii = Json::array();
  for (const auto& r : res.radii)
    radii.push_back({{"r_star", r.r_star}, {"cells", r.cells}, {"mean_n", r.mean_n}, {"var_n", r.var_n},
                     {"mu_p", r.mu_p}, {"sigma_p", r.sigma_p}, {"delta_alpha", r.delta_alpha},
                     {"delta_rel", r.delta_rel}, {"sigma_rel", r.sigma_rel}, {"clt_sigma_rel", r.clt_sigma_rel},
                     {"clt_delta_rel", r.clt_delta_rel}, {"compound_sigma_p", r.compound_sigma_p}});
  j["radii"] = radii;
  Json cj = Json::array();
  for (const auto& c : corr)
    cj.push_back({{"r_star", c.r_star}, {"pairs", c.pairs}, {"c", std::isfinite(c.c) ? Json(c.c) : Json()},
                  {"c_stderr", std::isfinite(c.c_stderr) ? Json(c.c_stderr) : Json()}});
  j["correlation"] = cj;
  return j;
}

namespace {

Json answer_json(const DesignAnswer& d) {
  auto j = [](double v) { return std::isfinite(v) ? Json(v) : Json(); };  // null = beyond the grid
  return Json{{"method", d.method}, {"n", j(d.n)}, {"n_low", j(d.n_low)}, {"n_high", j(d.n_high)},
              {"r_star", j(d.r_star)}, {"r_star_low", j(d.r_star_low)}, {"r_star_high", j(d.r_star_high)},
              {"note", d.note}};
}

}  // namespace

Json design_to_json(const Json& inputs, const DesignOptions& opt, const CellDesign& d) {
  Json j = summary_head("design-cell");
  j["inputs"] = inputs;
  j["options"] = {{"tolerance", opt.tolerance}, {"confidence", opt.confidence}, {"r_min", opt.cells.r_min},
                  {"r_max", opt.cells.r_max}, {"r_step", opt.cells.r_step}, {"cells", to_string(opt.cells.cells)},
                  {"bootstrap", opt.bootstrap}, {"seed", opt.seed}};
  j["direct"] = answer_json(d.direct);
  j["power_law"] = answer_json(d.power_law);
  j["power_law"]["exponent"] = {{"value", d.exponent}, {"ci_low", d.exponent_low}, {"ci_high", d.exponent_high}};
  j["clt"] = answer_json(d.clt);
  j["force_cv"] = d.force_cv;
  j["interval"] = {{"method", "percentile bootstrap, 95 %"}, {"resampling", d.resampling}, {"units", d.units},
                   {"resamples", d.resamples}};
  return j;
}

}  // namespace granforce
