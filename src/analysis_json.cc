#include "src/analysis_json.h"

namespace granforce {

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
  j["options"] = {{"r_min", opt.cells.r_min},
                  {"r_max", opt.cells.r_max},
                  {"r_step", opt.cells.r_step},
                  {"alpha", opt.alpha},
                  {"cells", to_string(opt.cells.cells)},
                  {"max_cells_per_wall", opt.cells.max_cells_per_wall},
                  {"n_min", opt.n_min},
                  {"bootstrap", opt.bootstrap},
                  {"null", null},
                  {"ensemble", opt.ensemble},
                  {"seed", opt.seed},
                  {"corr_bin", corr_opt.corr_bin},
                  {"corr_max", corr_opt.corr_max}};
  j.update(to_json(res, opt));
  j["correlation"] = to_json(corr);
  return j;
}

Json design_to_json(const Json& inputs, const DesignOptions& opt, const CellDesign& d) {
  Json j = summary_head("design-cell");
  j["inputs"] = inputs;
  j["options"] = {{"tolerance", opt.tolerance},
                  {"confidence", opt.confidence},
                  {"r_min", opt.cells.r_min},
                  {"r_max", opt.cells.r_max},
                  {"r_step", opt.cells.r_step},
                  {"cells", to_string(opt.cells.cells)},
                  {"max_cells_per_wall", opt.cells.max_cells_per_wall},
                  {"bootstrap", opt.bootstrap},
                  {"n_min", opt.n_min},
                  {"max_wall_fraction", opt.max_wall_fraction},
                  {"seed", opt.seed}};
  j.update(to_json(d));
  return j;
}

}  // namespace granforce
