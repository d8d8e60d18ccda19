// The JSON form of an analyser result: the one serialiser of CellAnalysis and CellDesign, used by
// `granforce analyze` / `design-cell` (which add "outputs" and write them), the studies and the
// Python module (python/bindings.cc returns them as dicts), so all say the same thing in the same keys.
//   n_delta_exponent / sigma_r_exponent: {value, ci_low, ci_high (null without an interval),
//     model_stderr, ci_level, no_interval, clt, least_squares {...}}
//   interval_method (null without an interval), interval_realisations, fit_range {n_min,
//   r_star_from, points}, cells {estimator, centres, used}, covered_fraction, warnings,
//   null_tests [{model, description, realisations, failed, n_delta {observed, p_value, mean, sd},
//   sigma_r {...}}], radii [...].
#pragma once

#include "src/cell_design.h"
#include "src/cell_statistics.h"
#include "src/correlation.h"
#include "src/json_summary.h"

namespace granforce {

// A finite number, or null.
Json number_or_null(double v);

Json to_json(const ExponentEstimate& e, double ci_level, double clt);
Json to_json(const NullTest& t);
Json to_json(const RadiusStatistics& r);
// Every result key of the analysis (no head, inputs or options: the caller adds those).
Json analysis_results_json(const CellAnalysis& a, const AnalysisOptions& opt);

// The whole summary of `granforce analyze`: summary_head("analyze"), inputs (one per wall,
// `names[i]` as its "file"), options (`null` names the null models asked for), the results of
// analysis_results_json and C(r).
Json analysis_to_json(const std::vector<WallForceField>& walls, const std::vector<std::string>& names,
                      const AnalysisOptions& opt, const std::string& null, const CorrelationOptions& corr_opt,
                      const CellAnalysis& res, const std::vector<CorrelationBin>& corr);

// The whole summary of `granforce design-cell`: head, the given inputs (file names or the model's
// description), options, the three answers, the preferred one, the exponent, force_cv, the interval.
Json design_to_json(const Json& inputs, const DesignOptions& opt, const CellDesign& d);

}  // namespace granforce
