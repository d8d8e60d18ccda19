// The JSON form of an analyser result: the one serialiser of CellAnalysis, used by `granforce
// analyze`, the studies and the Python module, so all of them say the same thing in the same keys.
//   n_delta_exponent / sigma_r_exponent: {value, ci_low, ci_high (null without an interval),
//     model_stderr, ci_level, no_interval, clt, least_squares {...}}
//   interval_method (null without an interval), interval_realisations, fit_range {n_min,
//   r_star_from, points}, cells {estimator, centres, used}, covered_fraction, warnings,
//   null_tests [{model, description, realisations, failed, n_delta {observed, p_value, mean, sd},
//   sigma_r {...}}], radii [...].
#pragma once

#include "src/cell_statistics.h"
#include "src/json_summary.h"

namespace granforce {

// A finite number, or null.
Json number_or_null(double v);

Json to_json(const ExponentEstimate& e, double ci_level, double clt);
Json to_json(const NullTest& t);
Json to_json(const RadiusStatistics& r);
// Every result key of the analysis (no head, inputs or options: the caller adds those).
Json analysis_results_json(const CellAnalysis& a, const AnalysisOptions& opt);

}  // namespace granforce
