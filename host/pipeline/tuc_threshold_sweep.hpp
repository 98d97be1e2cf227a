// The loop-threshold sweep of `ratslam eval --tuc`: one full run of a TUC dataset per threshold,
// each into its own folder, and one summary.json with the ATE of every threshold and the best.
#pragma once

#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "frontends/loop_candidate_view_cells.hpp"

namespace ratslam {

struct TucSweepRow {
  double threshold = 0.0;
  double ate_rmse_m = 0.0;                 //!< final map
  double ate_rmse_online_m = 0.0;          //!< pose reported online
  double ate_rmse_dead_reckoning_m = 0.0;  //!< odometry alone
  std::size_t loop_closures = 0;
  std::size_t experiences = 0;
};

struct TucSweepOptions {
  std::string tuc;            //!< TUC input file (odom2 + loop lines)
  std::string trajectory_gt;  //!< ground truth (TUC point2 lines or time,x,y[,th] CSV)
  std::vector<double> thresholds;
  double view_period_s = frontends::LoopCandidateParams{}.view_period_s;
  std::string out_dir;  //!< runs in out_dir/threshold_<t>/, the table in out_dir/summary.json
};

//! Runs every threshold with `config` and writes the table (atomically, after the last run).
//! Throws what the runs throw (bad input names the file and line) before writing the table.
std::vector<TucSweepRow> run_tuc_threshold_sweep(const SystemConfig& config,
                                                 const TucSweepOptions& options);

}  // namespace ratslam
