// The pick and the tuning's outputs.
#include "tune/tune_report.hpp"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

#include "config/ini_config.hpp"
#include "io/atomic_file.hpp"
#include "pipeline/evaluation.hpp"

namespace ratslam::tune {
namespace {

// Each calibration set's fixed settings (tune --fixed), "set 1: frontend=gist sequence.length=40;
// set 2: ..."; empty when no set has any.
std::string fixed_settings_text(const TuneSpec& spec) {
  std::string text;
  bool any = false;
  for (std::size_t k = 0; k < spec.sets.size(); ++k) {
    std::string set = "set " + std::to_string(k + 1) + ":";
    for (const auto& [setting, value] : spec.sets[k].fixed) set += " " + setting + "=" + value;
    if (spec.sets[k].fixed.empty()) set += " none";
    any = any || !spec.sets[k].fixed.empty();
    text += (text.empty() ? "" : "; ") + set;
  }
  return any ? text : std::string();
}

std::string fixed3(double v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << v;
  return out.str();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// "0.825 / 0.959": the fraction on the map at the true place / map precision.
std::string map_cell(const std::optional<MapCounts>& m) {
  return m ? fixed3(m->localised_fraction()) + " / " + fixed3(m->precision()) : std::string();
}

std::string trials_csv(const std::vector<TrialResult>& results, std::size_t chosen) {
  std::ostringstream out;
  out << "trial,settings,frontend,chosen,choose_best_f1,choose_threshold,choose_auc,"
         "choose_recall_at_100_precision,report_best_f1,report_f1_at_chosen_threshold,"
         "report_precision_at_chosen_threshold,report_recall_at_chosen_threshold,"
         "choose_map_localised,choose_map_precision,report_map_localised,report_map_precision,"
         "seconds,error\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const TrialResult& r = results[i];
    out << r.index << "," << csv_field(r.label) << "," << csv_field(r.frontend) << ","
        << (i == chosen ? 1 : 0) << ",";
    if (r.error.empty())
      out << r.choose.summary.best_f1 << "," << r.choose.summary.threshold_at_best_f1 << ","
          << r.choose.summary.auc << "," << r.choose.summary.recall_at_100_precision << ","
          << r.report.summary.best_f1 << "," << r.report_at_chosen_threshold.f1 << ","
          << r.report_at_chosen_threshold.precision << "," << r.report_at_chosen_threshold.recall;
    else
      out << ",,,,,,,";
    if (r.error.empty() && r.choose_map && r.report_map)
      out << "," << r.choose_map->localised_fraction() << "," << r.choose_map->precision() << ","
          << r.report_map->localised_fraction() << "," << r.report_map->precision();
    else
      out << ",,,,";
    out << "," << r.seconds << "," << csv_field(r.error) << "\n";
  }
  return out.str();
}

std::string report_md(const TuneSpec& spec, const std::vector<TrialResult>& results,
                      std::size_t chosen, double seconds) {
  const TrialResult& c = results[chosen];
  std::ostringstream out;
  out << "# ratslam tune\n\n"
      << "Base configuration " << spec.base_label << "; " << results.size() << " trials in "
      << fixed3(seconds) << " s; the pick reads the choose part only"
      << (spec.objective.map
              ? std::string(", by its map (--objective map): the most frames on the map at the "
                            "true place at map precision >= ") +
                    fixed3(spec.objective.min_map_precision) +
                    ", from a full RatSLAM run of each part at the trial's choose best-F1 "
                    "threshold (map_calibration.hpp); map columns: at the true place / map "
                    "precision"
              : std::string(spec.objective.worst_set
                                ? ", by its worst set (--pick worst-set): the smallest largest "
                                  "shortfall of the trial's choose best F1 on any one set from "
                                  "that set's best over every trial, then the pooled best F1"
                                : ", by its view cells' best F1"))
      << ".\n\n";
  for (std::size_t k = 0; k < spec.sets.size(); ++k) {
    const CalibrationSet& set = spec.sets[k];
    const std::size_t m = set.choose_queries();
    const TrialResult& own = c.per_set.empty() ? c : c.per_set[k];
    out << "**Calibration set " << k + 1 << ".** ";
    if (set.one_sequence())
      out << "One sequence of " << set.query_images.size()
          << " frames revisiting itself (loops at least " << set.min_gap
          << " frames back). Frames 0.." << m - 1 << " choose, frames " << m << ".."
          << set.query_images.size() - 1 << " report (" << own.choose.curve.front().counts.positives
          << " and " << own.report.curve.front().counts.positives
          << " frames with a true place): each frame is matched online against the earlier "
             "frames only, so no report frame reaches a choice.\n\n";
    else
      out << set.reference_images.size() << " references, " << set.query_images.size()
          << " queries. Queries 0.." << m - 1
          << " choose (matched alone against every reference), queries " << m << ".."
          << set.query_images.size() - 1 << " report (matched alone too)"
          << (set.skip_queries > 0
                  ? "; each part scored from its query " + std::to_string(set.skip_queries) +
                        " on (--same-queries: the queries every trial decides)"
                  : std::string())
          << ".\n\n";
  }
  if (spec.sets.size() > 1) {
    out << "Several sets: each swept on the same uniqueness grid and their counts summed "
           "(calibration_sets.hpp). The chosen trial on each set at the chosen threshold:\n\n"
        << "| set | choose F1 (P / R) | report F1 (P / R) |"
        << (spec.objective.map ? " choose map | report map |\n|---|---|---|---|---|\n"
                               : "\n|---|---|---|\n");
    for (std::size_t k = 0; k < c.per_set.size(); ++k) {
      const eval::PrPoint& a = c.per_set[k].choose.curve.at(c.choose.summary.best_index);
      const eval::PrPoint& b = c.per_set[k].report.curve.at(c.choose.summary.best_index);
      out << "| " << k + 1 << " | " << fixed3(a.f1) << " (" << fixed3(a.precision) << " / "
          << fixed3(a.recall) << ") | " << fixed3(b.f1) << " (" << fixed3(b.precision) << " / "
          << fixed3(b.recall) << ") |";
      if (spec.objective.map)
        out << " " << map_cell(c.per_set[k].choose_map) << " | "
            << map_cell(c.per_set[k].report_map) << " |";
      out << "\n";
    }
    out << "\n";
    if (spec.objective.worst_set) {
      // Each set's best over every trial, and the chosen trial's own (at its own threshold).
      out << "| set | best choose F1 of any trial | the chosen trial's | shortfall |\n"
          << "|---|---|---|---|\n";
      for (std::size_t k = 0; k < c.per_set.size(); ++k) {
        double best = 0.0;
        for (const TrialResult& r : results)
          if (r.error.empty()) best = std::max(best, r.per_set.at(k).choose.summary.best_f1);
        const double own = c.per_set[k].choose.summary.best_f1;
        out << "| " << k + 1 << " | " << fixed3(best) << " | " << fixed3(own) << " | "
            << fixed3(best - own) << " |\n";
      }
      out << "\n";
    }
  }
  const std::vector<std::size_t> tied = tied_trials(results, chosen, spec.objective);
  if (tied.size() > 1 && spec.objective.map) {
    out << "**Tie.** " << tied.size() << " trials' choose maps rank the same ("
        << map_cell(c.choose_map) << "; trials";
    for (std::size_t i : tied) out << " " << results[i].index;
    out << "): the pick among them is by the view cells' choose best F1, then the plateau of "
           "thresholds at it, then the lowest trial index. A longer or harder calibration set "
           "would decide; their report columns show the spread.\n\n";
  } else if (tied.size() > 1 && spec.objective.worst_set) {
    out << "**Tie.** " << tied.size() << " trials have the same worst-set shortfall; the pick "
        << "among them is by the pooled choose best F1, its plateau, then the lowest trial "
           "index.\n\n";
  } else if (tied.size() > 1) {
    out << "**Tie.** " << tied.size() << " trials reach the same choose best F1 ("
        << fixed3(c.choose.summary.best_f1) << "; trials";
    for (std::size_t i : tied)
      out << " " << results[i].index << " (best at " << best_f1_plateau(results[i])
          << " thresholds)";
    out << "): the choose part cannot tell them apart by F1; the pick is the one whose best F1 "
           "holds at the most thresholds, then the lowest trial index. A longer or harder "
           "calibration set would decide; their report column shows the spread.\n\n";
  }
  out << "**Chosen:** trial " << c.index << ", " << c.label << " (front end " << c.frontend
      << "), uniqueness threshold " << c.choose.summary.threshold_at_best_f1 << ": choose best F1 "
      << fixed3(c.choose.summary.best_f1) << "; report F1 at that threshold "
      << fixed3(c.report_at_chosen_threshold.f1) << " (P "
      << fixed3(c.report_at_chosen_threshold.precision) << ", R "
      << fixed3(c.report_at_chosen_threshold.recall) << "), report best F1 "
      << fixed3(c.report.summary.best_f1) << " (oracle)"
      << (c.choose_map && c.report_map
              ? "; map at that threshold: choose " + map_cell(c.choose_map) + ", report " +
                    map_cell(c.report_map)
              : std::string())
      << ".\n\n";
  if (const std::string fixed = fixed_settings_text(spec); !fixed.empty())
    out << "Use it as `ratslam eval --config chosen.ini` with each route's own settings, as the "
           "calibration sets fixed them (`--fixed`; `frontend` is `--frontend`, "
           "`sequence.length` is `--sequence`): "
        << fixed << ".\n\n";
  else
    out << "Use it as `ratslam run --config chosen.ini --frontend " << c.frontend
        << "` (run takes its [sequence] length), and `ratslam eval --config chosen.ini "
           "--frontend "
        << c.frontend << " --sequence " << chosen_config(spec, c).sequence.length
        << "` (eval and match need --sequence).\n\n";
  out << "| trial | settings | choose best F1 | threshold | choose AUC | report F1 at threshold | "
         "report best F1 |"
      << (spec.objective.map ? " choose map | report map |" : "")
      << (spec.objective.worst_set ? " worst-set shortfall |" : "")
      << " s |\n|---|---|---|---|---|---|---|" << (spec.objective.map ? "---|---|" : "")
      << (spec.objective.worst_set ? "---|" : "") << "---|\n";
  const std::vector<double> shortfall = spec.objective.worst_set
                                            ? worst_set_shortfalls(results)
                                            : std::vector<double>(results.size(), 0.0);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const TrialResult& r = results[i];
    out << "| " << r.index << (i == chosen ? " **chosen**" : "") << " | " << r.label << " | ";
    if (r.error.empty())
      out << fixed3(r.choose.summary.best_f1) << " | " << r.choose.summary.threshold_at_best_f1
          << " | " << fixed3(r.choose.summary.auc) << " | "
          << fixed3(r.report_at_chosen_threshold.f1) << " | " << fixed3(r.report.summary.best_f1)
          << (spec.objective.map ? " | " + map_cell(r.choose_map) + " | " + map_cell(r.report_map)
                                 : std::string())
          << (spec.objective.worst_set ? " | " + fixed3(shortfall[i]) : std::string());
    else
      out << "failed: " << r.error << " | | | |" << (spec.objective.map ? " | |" : "")
          << (spec.objective.worst_set ? " |" : "");
    out << " | " << fixed3(r.seconds) << " |\n";
  }
  out << "\nCurves of the chosen trial: pr_choose.csv, pr_report.csv (threshold = uniqueness).\n";
  return out.str();
}

}  // namespace

std::size_t best_f1_plateau(const TrialResult& r) {
  std::size_t n = 0;
  for (const eval::PrPoint& p : r.choose.curve) n += p.f1 == r.choose.summary.best_f1 ? 1 : 0;
  return n;
}

namespace {

// The map objective's order of two trials' choose maps: 1 when a is better, -1 when b is, 0 when
// the map cannot tell them apart (map_calibration.hpp).
int compare_maps(const TrialResult& a, const TrialResult& b, const TuneObjective& objective) {
  const MapCounts &x = *a.choose_map, &y = *b.choose_map;
  const bool x_meets = x.precision() >= objective.min_map_precision;
  const bool y_meets = y.precision() >= objective.min_map_precision;
  if (x_meets != y_meets) return x_meets ? 1 : -1;
  const double u = x_meets ? x.localised_fraction() : x.precision();
  const double v = y_meets ? y.localised_fraction() : y.precision();
  return u > v ? 1 : (u < v ? -1 : 0);
}

bool has_map(const TrialResult& r) { return r.choose_map.has_value(); }

// A trial's choose best F1 on each set (one set: its own).
std::vector<double> set_f1s(const TrialResult& r) {
  if (r.per_set.empty()) return {r.choose.summary.best_f1};
  std::vector<double> f1;
  for (const TrialResult& s : r.per_set) f1.push_back(s.choose.summary.best_f1);
  return f1;
}

}  // namespace

std::vector<double> worst_set_shortfalls(const std::vector<TrialResult>& results) {
  std::vector<double> best;
  for (const TrialResult& r : results) {
    if (!r.error.empty()) continue;
    const std::vector<double> f1 = set_f1s(r);
    if (best.empty()) best.assign(f1.size(), 0.0);
    if (f1.size() != best.size())
      throw SearchSpaceError("tune: the trials were scored on different numbers of sets");
    for (std::size_t k = 0; k < f1.size(); ++k) best[k] = std::max(best[k], f1[k]);
  }
  std::vector<double> shortfall(results.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i].error.empty()) continue;
    const std::vector<double> f1 = set_f1s(results[i]);
    shortfall[i] = 0.0;
    for (std::size_t k = 0; k < f1.size(); ++k)
      shortfall[i] = std::max(shortfall[i], best[k] - f1[k]);
  }
  return shortfall;
}

std::size_t pick_trial(const std::vector<TrialResult>& results, const TuneObjective& objective) {
  objective.validate();
  const std::vector<double> shortfall =
      objective.worst_set ? worst_set_shortfalls(results) : std::vector<double>();
  std::size_t best = results.size();
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i].error.empty()) continue;
    if (objective.map && !has_map(results[i]))
      throw SearchSpaceError("tune --objective map: trial " + std::to_string(results[i].index) +
                             " has no map scores (run with the view objective?)");
    if (best == results.size()) {
      best = i;
      continue;
    }
    if (objective.map) {
      const int order = compare_maps(results[i], results[best], objective);
      if (order != 0) {
        if (order > 0) best = i;
        continue;
      }
    }
    if (objective.worst_set && shortfall[i] != shortfall[best]) {
      if (shortfall[i] < shortfall[best]) best = i;
      continue;
    }
    const double f = results[i].choose.summary.best_f1, g = results[best].choose.summary.best_f1;
    if (f > g || (f == g && best_f1_plateau(results[i]) > best_f1_plateau(results[best]))) best = i;
  }
  if (best == results.size()) throw SearchSpaceError("tune: every trial failed");
  return best;
}

std::vector<std::size_t> tied_trials(const std::vector<TrialResult>& results, std::size_t chosen,
                                     const TuneObjective& objective) {
  const std::vector<double> shortfall =
      objective.worst_set ? worst_set_shortfalls(results) : std::vector<double>();
  std::vector<std::size_t> tied = {chosen};
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (i == chosen || !results[i].error.empty()) continue;
    const bool same = objective.map ? compare_maps(results[i], results[chosen], objective) == 0
                      : objective.worst_set ? shortfall[i] == shortfall[chosen]
                                            : results[i].choose.summary.best_f1 ==
                                                  results[chosen].choose.summary.best_f1;
    if (same) tied.push_back(i);
  }
  return tied;
}

SystemConfig chosen_config(const TuneSpec& spec, const TrialResult& chosen) {
  SystemConfig c = trial_of(spec.space, chosen.index).config(spec.base);
  c.sequence.uniqueness_threshold = chosen.choose.summary.threshold_at_best_f1;
  c.validate();
  return c;
}

std::vector<std::string> tune_output_files() {
  return {"chosen.ini",    "trials.csv", "pr_choose.csv",
          "pr_report.csv", "report.md",  "summary.json"};
}

void write_tune_outputs(const std::string& out, const TuneSpec& spec,
                        const std::vector<TrialResult>& results, std::size_t chosen,
                        double seconds) {
  namespace fs = std::filesystem;
  const fs::path dir(out);
  const TrialResult& c = results.at(chosen);
  const std::string fixed = fixed_settings_text(spec);
  const std::string use =
      fixed.empty() ? "use with --frontend " + c.frontend + " (eval, match: --sequence " +
                          std::to_string(chosen_config(spec, c).sequence.length) + ")"
                    : "use with each route's own front end and --sequence, as tuned: " + fixed;
  const std::string ini = "# ratslam tune: trial " + std::to_string(c.index) + " (" + c.label +
                          "); " + use + "\n" + format_ini_config(chosen_config(spec, c));
  write_file_atomically((dir / "chosen.ini").string(), ini);
  write_file_atomically((dir / "trials.csv").string(), trials_csv(results, chosen));
  eval::write_pr_csv(c.choose.curve, (dir / "pr_choose.csv").string());
  eval::write_pr_csv(c.report.curve, (dir / "pr_report.csv").string());
  write_file_atomically((dir / "report.md").string(), report_md(spec, results, chosen, seconds));
  nlohmann::json trials = nlohmann::json::array();
  for (const TrialResult& r : results) trials.push_back(trial_result_json(r));
  nlohmann::json tied_indices = nlohmann::json::array();
  for (std::size_t i : tied_trials(results, chosen, spec.objective))
    tied_indices.push_back(results[i].index);
  nlohmann::json sets = nlohmann::json::array();
  for (const CalibrationSet& set : spec.sets)
    sets.push_back({{"one_sequence", set.one_sequence()},
                    {"choose_queries", set.choose_queries()},
                    {"report_queries", set.query_images.size() - set.choose_queries()}});
  nlohmann::json summary = {{"chosen_trial", c.index},
                            {"chosen_frontend", c.frontend},
                            {"chosen_settings", c.label},
                            {"chosen_threshold", c.choose.summary.threshold_at_best_f1},
                            {"tied_trials", tied_indices},
                            {"sets", sets},
                            {"choose_best_f1", c.choose.summary.best_f1},
                            {"report_f1_at_chosen_threshold", c.report_at_chosen_threshold.f1},
                            {"report_best_f1", c.report.summary.best_f1},
                            {"objective", spec.objective.objective_name()},
                            {"pick", spec.objective.pick_name()},
                            {"seconds", seconds},
                            {"trials", trials}};
  if (spec.objective.worst_set)
    summary["worst_set_shortfall"] = worst_set_shortfalls(results).at(chosen);
  if (spec.objective.map) {
    summary["min_map_precision"] = spec.objective.min_map_precision;
    if (c.choose_map && c.report_map) {
      summary["choose_map_localised"] = c.choose_map->localised_fraction();
      summary["choose_map_precision"] = c.choose_map->precision();
      summary["report_map_localised"] = c.report_map->localised_fraction();
      summary["report_map_precision"] = c.report_map->precision();
    }
  }
  write_file_atomically((dir / "summary.json").string(), summary.dump(1) + "\n");
}

}  // namespace ratslam::tune
