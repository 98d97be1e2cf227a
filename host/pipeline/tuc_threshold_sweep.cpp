#include "pipeline/tuc_threshold_sweep.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/tuc_dataset.hpp"
#include "pipeline/sequence_runner.hpp"
#include "pipeline/tuc_input.hpp"

namespace ratslam {

std::vector<TucSweepRow> run_tuc_threshold_sweep(const SystemConfig& config,
                                                 const TucSweepOptions& options) {
  if (options.thresholds.empty()) throw std::invalid_argument("no loop thresholds to sweep");
  if (options.trajectory_gt.empty())
    throw std::invalid_argument("a TUC sweep needs the ground truth (--trajectory-gt)");
  for (double t : options.thresholds) {  // every value before the first run
    frontends::LoopCandidateParams loops;
    loops.threshold = t;
    loops.view_period_s = options.view_period_s;
    loops.validate();
  }
  const TucDataset data = load_tuc_dataset(options.tuc);  // read once, for every threshold
  std::vector<TucSweepRow> rows;
  for (double t : options.thresholds) {
    frontends::LoopCandidateParams loops;
    loops.threshold = t;
    loops.view_period_s = options.view_period_s;
    SequenceInput input;
    RunOptions run;
    char name[40];
    std::snprintf(name, sizeof name, "threshold_%g", t);
    run.out_dir = (std::filesystem::path(options.out_dir) / name).string();
    run.progress = false;
    run.plots = false;
    run.trajectory_gt = options.trajectory_gt;
    use_tuc_dataset(data, options.tuc, loops, input, run);
    const RunSummary s = run_sequence(config, input, run);
    if (!s.accuracy) throw std::logic_error("TUC sweep: the run computed no trajectory error");
    rows.push_back({t, s.accuracy->final_map.rmse_m, s.accuracy->online.rmse_m,
                    s.accuracy->dead_reckoning.rmse_m, s.loop_closures, s.experiences});
    spdlog::info("loop threshold {}: ATE final map {:.3f} m, online {:.3f} m ({} loop closures)", t,
                 rows.back().ate_rmse_m, rows.back().ate_rmse_online_m, s.loop_closures);
  }
  nlohmann::json table = nlohmann::json::array();
  std::size_t best = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const TucSweepRow& r = rows[i];
    table.push_back({{"loop_threshold", r.threshold},
                     {"ate_rmse_m", r.ate_rmse_m},
                     {"ate_rmse_online_m", r.ate_rmse_online_m},
                     {"ate_rmse_dead_reckoning_m", r.ate_rmse_dead_reckoning_m},
                     {"loop_closures", r.loop_closures},
                     {"experiences", r.experiences}});
    if (r.ate_rmse_m < rows[best].ate_rmse_m) best = i;
  }
  const nlohmann::json summary = {{"tuc", options.tuc},
                                  {"trajectory_gt", options.trajectory_gt},
                                  {"map_solver", config.experience_map.map_solver},
                                  {"view_period_s", options.view_period_s},
                                  {"thresholds", table},
                                  {"best_loop_threshold", rows[best].threshold},
                                  {"best_ate_rmse_m", rows[best].ate_rmse_m}};
  write_file_atomically((std::filesystem::path(options.out_dir) / "summary.json").string(),
                        summary.dump(2) + "\n");
  return rows;
}

}  // namespace ratslam
