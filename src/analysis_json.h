// The JSON summaries of `granforce analyze` and `granforce design-cell`, one serialiser each. The
// CLI (src/cli/cmd_analyze.cc, cmd_design_cell.cc) adds its "outputs" and writes them; the Python
// module (python/bindings.cc) returns them as dicts. One function, so both say the same thing.
#pragma once

#include <string>
#include <vector>

#include "src/cell_design.h"
#include "src/cell_statistics.h"
#include "src/correlation.h"
#include "src/json_summary.h"
#include "src/wall_force_field.h"

namespace granforce {

// summary_head("analyze"), inputs (one per wall, `names[i]` as its "file"), options, both
// exponents with their intervals, the per-R table and C(r).
Json analysis_to_json(const std::vector<WallForceField>& walls, const std::vector<std::string>& names,
                      const AnalysisOptions& opt, const CorrelationOptions& corr_opt, const CellAnalysis& res,
                      const std::vector<CorrelationBin>& corr);

// summary_head("design-cell"), the given inputs (file names or the model's description), options,
// the three answers, the exponent, force_cv and the interval.
Json design_to_json(const Json& inputs, const DesignOptions& opt, const CellDesign& d);

}  // namespace granforce
