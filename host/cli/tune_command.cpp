// `ratslam tune`: search a declared space of settings on a calibration set (a reference and a
// query traversal, or one sequence that revisits itself, with ground truth), choose on the first
// part of the queries, report on the rest, and write the chosen INI and a report (host/tune/). For
// batch schedulers the same work splits into --trials-out (the trial list), --run-trial K (one
// trial) and --merge (the pick).
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/config_options.hpp"
#include "cli/output_option.hpp"
#include "io/atomic_file.hpp"
#include "io/frame_source.hpp"
#include "io/output_folder.hpp"
#include "tune/calibration.hpp"
#include "tune/sequence_calibration.hpp"
#include "tune/tune_report.hpp"
#include "tune/tune_spec.hpp"

namespace ratslam::cli {
// (A named namespace of its own: the subcommands compile as one unity batch.)
namespace tune_command {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

//! The base configuration without --config or --preset: no pixel crop, so any image size works.
constexpr const char* kTuneDefaultPreset = "gardens_point";

struct TuneArguments {
  // Repeatable: pairs by order, then the one-sequence sets; one ground truth for all or one each.
  std::vector<std::string> reference_dirs, query_dirs, images_dirs, ground_truths;
  std::string space_file, out_dir;
  std::vector<long long> tolerances;  // none: each set's default; one for all, or one per set
  std::vector<std::string> fixed;     // --fixed: as tolerances
  long long min_gap = 10;
  bool same_queries = false;
  std::string objective = "view";  // --objective view|map
  double map_precision = 0.95;     // --map-precision
  std::string pick = "pooled";     // --pick pooled|worst-set
  double split = 0.5;
  std::string frontend = "raw";
  ConfigChoice config;
  bool overwrite = false;
  std::string trials_out;          // --trials-out FILE
  std::string trials_file;         // --trials FILE (with --run-trial or --merge)
  long long run_trial = -1;        // --run-trial K
  std::vector<std::string> merge;  // --merge DIR...
};

std::string trial_file_name(std::size_t k) { return "trial_" + std::to_string(k) + ".json"; }

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
}

tune::TuneSpec spec_of(const TuneArguments& args) {
  tune::CalibrationInputs in;
  in.reference_folders = args.reference_dirs;
  in.query_folders = args.query_dirs;
  in.sequence_folders = args.images_dirs;
  in.ground_truths = args.ground_truths;
  in.tolerances = args.tolerances;
  in.fixed = args.fixed;
  in.split = args.split;
  in.min_gap = static_cast<std::size_t>(args.min_gap);
  tune::TuneSpec spec;
  try {
    spec.sets = tune::make_calibration_sets(in);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string(e.what()) +
                     " (--reference/--query, --images, --ground-truth, --tolerance, --fixed; or "
                     "--trials FILE)");
  }
  LabelledConfig base = args.config.resolve_one(kTuneDefaultPreset);
  spec.base = tune::tune_base_config(base.config);
  spec.base_label = base.label;
  spec.default_frontend = args.frontend;
  try {
    spec.objective = tune::make_tune_objective(args.objective, args.map_precision, args.pick);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string(e.what()) + " (--objective, --pick)");
  }
  spec.space = args.space_file.empty() ? tune::default_search_space()
                                       : tune::load_search_space(args.space_file);
  tune::prepare_tune_trials(spec, args.same_queries);
  // --same-queries skips each part's first L - 1 queries, the only ones start_length changes.
  for (const tune::SearchAxis& axis : spec.space.axes)
    if (args.same_queries && axis.setting == "sequence.start_length" && axis.values.size() > 1)
      spdlog::warn(
          "--same-queries skips the queries sequence.start_length changes (each pair part's "
          "first L - 1): on pairs every start_length will score the same; drop --same-queries to "
          "tune it (with L fixed per set, --fixed, no trial has more undecided queries than "
          "another)");
  return spec;
}

void log_pick(const tune::TrialResult& c) {
  spdlog::info(
      "chosen: trial {} ({}), choose best F1 {:.3f} at uniqueness {}; report F1 at that "
      "threshold {:.3f}, report best F1 {:.3f}",
      c.index, c.label, c.choose.summary.best_f1, c.choose.summary.threshold_at_best_f1,
      c.report_at_chosen_threshold.f1, c.report.summary.best_f1);
  if (c.choose_map && c.report_map)
    spdlog::info(
        "chosen trial's map: choose {:.3f} at the true place (map precision {:.3f}), report "
        "{:.3f} ({:.3f})",
        c.choose_map->localised_fraction(), c.choose_map->precision(),
        c.report_map->localised_fraction(), c.report_map->precision());
}

void write_outputs(const TuneArguments& args, const tune::TuneSpec& spec,
                   const std::vector<tune::TrialResult>& results, double seconds) {
  OutputFolder folder(args.out_dir, tune::tune_output_files(), args.overwrite);
  const std::size_t chosen = tune::pick_trial(results, spec.objective);
  tune::write_tune_outputs(folder.path().string(), spec, results, chosen, seconds);
  folder.commit();
  log_pick(results[chosen]);
  const std::size_t tied = tune::tied_trials(results, chosen, spec.objective).size();
  if (tied > 1)
    spdlog::warn(
        "{} trials tie at the chosen trial's choose {}: the choose part cannot tell them "
        "apart (report.md lists them); a longer or harder calibration set would decide",
        tied, spec.objective.map ? "map" : "best F1");
  spdlog::info("outputs in {}", args.out_dir);
}

void execute(const TuneArguments& args) {
  const auto start = Clock::now();
  const bool batch = args.run_trial >= 0 || !args.merge.empty();
  if (batch && args.trials_file.empty())
    throw InputError("--run-trial and --merge read the trial list: give --trials FILE");
  if (!batch && args.trials_out.empty() && args.out_dir.empty())
    throw InputError("tune needs --out DIR (or --trials-out FILE)");
  const tune::TuneSpec spec =
      batch ? tune::spec_from_json(read_json(args.trials_file)) : spec_of(args);
  const std::vector<tune::Trial> trials =
      tune::enumerate_trials(spec.space, spec.base, spec.default_frontend);
  if (!args.trials_out.empty()) {
    write_file_atomically(args.trials_out, tune::spec_json(spec).dump(1) + "\n");
    spdlog::info(
        "{} trials in {}: run each with `ratslam tune --trials {} --run-trial K --out DIR`,"
        " then `--merge DIR`",
        trials.size(), args.trials_out, args.trials_out);
    return;
  }
  if (args.out_dir.empty()) throw InputError("--run-trial and --merge need --out DIR");
  if (args.run_trial >= 0) {
    const auto k = static_cast<std::size_t>(args.run_trial);
    if (k >= trials.size())
      throw InputError("--run-trial " + std::to_string(k) + ": the list has " +
                       std::to_string(trials.size()) + " trials (0.." +
                       std::to_string(trials.size() - 1) + ")");
    OutputFolder folder(args.out_dir, {trial_file_name(k)}, args.overwrite);
    const tune::TrialResult r =
        tune::run_trial(spec.sets, trials[k], spec.base, spec.default_frontend, spec.objective);
    write_file_atomically((fs::path(folder.path()) / trial_file_name(k)).string(),
                          tune::trial_result_json(r).dump(1) + "\n");
    folder.commit();
    spdlog::info("trial {} ({}): {}", k, r.label,
                 r.error.empty() ? "choose best F1 " + std::to_string(r.choose.summary.best_f1)
                                 : "failed: " + r.error);
    return;
  }
  std::vector<tune::TrialResult> results;
  if (!args.merge.empty()) {
    // Every trial once, from whichever folder holds it.
    results.resize(trials.size());
    std::vector<bool> found(trials.size(), false);
    for (const std::string& dir : args.merge)
      for (std::size_t k = 0; k < trials.size(); ++k) {
        const fs::path p = fs::path(dir) / trial_file_name(k);
        if (found[k] || !fs::exists(p)) continue;
        results[k] = tune::trial_result_from_json(read_json(p.string()));
        if (results[k].index != k)
          throw InputError(p.string() + " holds trial " + std::to_string(results[k].index));
        found[k] = true;
      }
    for (std::size_t k = 0; k < trials.size(); ++k)
      if (!found[k])
        throw InputError("--merge: no " + trial_file_name(k) + " in the folders given (trial " +
                         std::to_string(k) + ", " + trials[k].label() + ")");
  } else {
    for (std::size_t k = 0; k < spec.sets.size(); ++k) {
      const tune::CalibrationSet& set = spec.sets[k];
      if (set.one_sequence())
        spdlog::info("tune: set {}: one sequence of {} frames (choose: the first {})", k + 1,
                     set.query_images.size(), set.choose_queries());
      else
        spdlog::info("tune: set {}: {} references and {} queries (choose: the first {})", k + 1,
                     set.reference_images.size(), set.query_images.size(), set.choose_queries());
    }
    spdlog::info("tune: {} trials, base {}", trials.size(), spec.base_label);
    results = tune::run_trials(spec.sets, trials, spec.base, spec.default_frontend, spec.objective);
  }
  write_outputs(args, spec, results, std::chrono::duration<double>(Clock::now() - start).count());
}

}  // namespace
}  // namespace tune_command

void add_tune_command(CLI::App& app) {
  using tune_command::TuneArguments;
  auto args = std::make_shared<TuneArguments>();
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Search a space of settings on a calibration set (reference + query traversals, or one "
      "sequence that revisits itself, with ground truth): choose on the first part of the "
      "queries, report on the rest, write the chosen INI and a report");
  cmd->add_option("--reference", args->reference_dirs,
                  "reference image folder (natural order); repeat with --query for several "
                  "pairs, scored as one calibration set");
  cmd->add_option("--query", args->query_dirs, "query image folder (natural order)");
  cmd->add_option("--images", args->images_dirs,
                  "one sequence that revisits itself (natural order), each frame matched online "
                  "against the earlier ones as `ratslam eval --sequence` does; repeatable, and "
                  "with pairs");
  cmd->add_option("--ground-truth", args->ground_truths,
                  "correspondence CSV (index,<reference folder>,<query folder>,...); for --images "
                  "a pair list CSV (query_image,matching_image) or an N x N matrix image; one for "
                  "every set, or one per set (the pairs first)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--tolerance", args->tolerances,
                  "places either side that still count as the true place (default 3; 0 with "
                  "--images); one for every set, or one per set (the pairs first)")
      ->check(CLI::Range(0LL, 100000LL));
  cmd->add_option("--fixed", args->fixed,
                  "settings every trial gets on a set, after its own: what each route decides "
                  "rather than the tuned configuration, e.g. 'frontend=gist sequence.length=10' "
                  "(space-separated setting=value, settings as --space names them; not one the "
                  "space varies); one for every set, or one per set (the pairs first)");
  cmd->add_option("--min-gap", args->min_gap,
                  "with --images: a frame closes a loop only onto frames at least this many "
                  "earlier (as eval's --min-gap)")
      ->capture_default_str()
      ->check(CLI::Range(0LL, 1000000LL));
  cmd->add_flag("--same-queries", args->same_queries,
                "pairs: score every trial on the same queries, those from the space's longest L "
                "- 1 of each part on (the first L - 1 of a part have no sequence; on a short "
                "calibration stretch that loss would favour short sequences)");
  cmd->add_option("--objective", args->objective,
                  "what the pick reads on the choose part: view (the view cells' best F1) or map "
                  "(each trial also runs the whole system at its choose best-F1 threshold, and "
                  "the pick is the most frames on the map at the true place at --map-precision; "
                  "the only objective that can choose the map's own keys, e.g. "
                  "ratslam.exp_anchor_uniqueness)")
      ->capture_default_str()
      ->check(CLI::IsMember({"view", "map"}));
  cmd->add_option("--map-precision", args->map_precision,
                  "with --objective map: the map precision (localised / (localised + wrong)) a "
                  "trial must reach on the choose part to compete on frames localised")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--pick", args->pick,
                  "several sets: pooled (the best F1 of their summed counts, where the set with "
                  "the most frames weighs most) or worst-set (the smallest largest shortfall of a "
                  "trial on any one set from that set's best trial: a setting good on every "
                  "condition)")
      ->capture_default_str()
      ->check(CLI::IsMember({"pooled", "worst-set"}));
  cmd->add_option("--split", args->split,
                  "fraction of the queries (with --images: of the frames with a true place), "
                  "from the first, that chooses; the rest reports")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 0.99));
  cmd->add_option("--space", args->space_file,
                  "search space: INI ([space] setting = v1, v2, ...) or JSON ({\"setting\": "
                  "[v1, v2]}); settings: frontend or section.key (default: frontend raw, gist, "
                  "raw+gist x sequence.length 10, 20 x sequence.enhancement_radius 5, 10, 20)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--frontend", args->frontend, "front end when the space has no frontend axis")
      ->capture_default_str();
  add_config_options(cmd, args->config, ConfigCount::kOne,
                     std::string("default ") + tune_command::kTuneDefaultPreset +
                         "; the base every trial's settings are applied to");
  cmd->add_option("--out", args->out_dir, "output folder (chosen.ini, report.md, ...)");
  cmd->add_flag("--overwrite", args->overwrite,
                "the output folder may hold an earlier tuning's outputs: remove exactly those");
  cmd->add_option("--trials-out", args->trials_out,
                  "write the trial list (JSON, everything a trial needs) and stop: for batch "
                  "schedulers (Slurm arrays: one --run-trial per task, then --merge)");
  cmd->add_option("--trials", args->trials_file, "the trial list --trials-out wrote")
      ->check(CLI::ExistingFile);
  cmd->add_option("--run-trial", args->run_trial,
                  "run trial K of --trials alone; writes trial_K.json into --out")
      ->check(CLI::Range(0LL, 1000000LL));
  cmd->add_option("--merge", args->merge,
                  "folders holding trial_K.json of every trial of --trials: pick and write the "
                  "outputs into --out");
  cmd->callback([args] { tune_command::execute(*args); });
}

}  // namespace ratslam::cli
