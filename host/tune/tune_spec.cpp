// The spec and the trial results as JSON.
#include "tune/tune_spec.hpp"

#include <stdexcept>

#include "config/ini_config.hpp"

namespace ratslam::tune {
namespace {

using nlohmann::json;

json curve_json(const std::vector<eval::PrPoint>& curve) {
  json out = json::array();
  for (const eval::PrPoint& p : curve)
    out.push_back({p.threshold, p.counts.true_matches, p.counts.false_matches, p.counts.positives,
                   p.counts.view_cells});
  return out;
}

std::vector<eval::PrPoint> curve_from_json(const json& j) {
  std::vector<eval::PrPoint> curve;
  for (const json& p : j) {
    eval::MatchCounts c;
    c.true_matches = p.at(1).get<std::size_t>();
    c.false_matches = p.at(2).get<std::size_t>();
    c.positives = p.at(3).get<std::size_t>();
    c.view_cells = p.at(4).get<std::size_t>();
    curve.push_back(eval::make_pr_point(p.at(0).get<double>(), c));
  }
  return curve;
}

json part_json(const PartScores& s) {
  return {{"queries", s.queries},
          {"curve", curve_json(s.curve)},
          {"fixed", curve_json({s.at_fixed_threshold})}};
}

PartScores part_from_json(const json& j) {
  PartScores s;
  s.queries = j.at("queries").get<std::size_t>();
  s.curve = curve_from_json(j.at("curve"));
  s.summary = eval::summarise_curve(s.curve);  // recomputed: the curve is the record
  s.at_fixed_threshold = curve_from_json(j.at("fixed")).at(0);
  return s;
}

json map_json(const MapCounts& m) { return {m.frames, m.localised, m.wrong, m.made_new}; }

MapCounts map_from_json(const json& j) {
  MapCounts m;
  m.frames = j.at(0).get<std::size_t>();
  m.localised = j.at(1).get<std::size_t>();
  m.wrong = j.at(2).get<std::size_t>();
  m.made_new = j.at(3).get<std::size_t>();
  if (m.localised + m.wrong + m.made_new != m.frames)
    throw std::invalid_argument("map counts that do not add up to their frames");
  return m;
}

// A list of settings as an object (nlohmann's sorts its keys): the settings of one list are
// distinct, so their order does not change the configuration they make (Trial::config).
json settings_json(const std::vector<std::pair<std::string, std::string>>& settings) {
  json j = json::object();
  for (const auto& [s, v] : settings) j[s] = v;
  return j;
}

}  // namespace

std::vector<Trial> prepare_tune_trials(TuneSpec& spec, bool same_queries) {
  std::vector<Trial> trials = enumerate_trials(spec.space, spec.base, spec.default_frontend);
  check_fixed_settings(spec.sets, trials, spec.base, spec.default_frontend);
  if (same_queries) score_same_queries(spec.sets, trials, spec.base);
  return trials;
}

SystemConfig tune_base_config(SystemConfig base) {
  if (base.sequence.length == 0) base.sequence.length = kDefaultTuneSequenceLength;
  base.validate();
  return base;
}

json spec_json(const TuneSpec& spec) {
  json space = json::array();
  for (const SearchAxis& a : spec.space.axes)
    space.push_back({{"setting", a.setting}, {"values", a.values}});
  json trials = json::array();
  for (std::size_t k = 0; k < spec.space.trials(); ++k) {
    const Trial t = trial_of(spec.space, k);
    trials.push_back({{"index", k}, {"settings", settings_json(t.settings)}});
  }
  json sets = json::array();
  for (const CalibrationSet& set : spec.sets)
    sets.push_back({{"reference_images", set.reference_images},
                    {"query_images", set.query_images},
                    {"ground_truth", set.ground_truth},
                    {"tolerance", set.tolerance},
                    {"split", set.split},
                    {"min_gap", set.min_gap},
                    {"choose_frames", set.choose_frames},
                    {"skip_queries", set.skip_queries},
                    {"fixed", settings_json(set.fixed)}});
  return {{"sets", sets},
          {"base_config", format_ini_config(spec.base)},
          {"base_label", spec.base_label},
          {"default_frontend", spec.default_frontend},
          {"objective",
           {{"map", spec.objective.map},
            {"min_map_precision", spec.objective.min_map_precision},
            {"worst_set", spec.objective.worst_set}}},
          {"space", space},
          {"trials", trials}};
}

TuneSpec spec_from_json(const json& j) {
  try {
    TuneSpec s;
    for (const json& js : j.at("sets")) {
      CalibrationSet set;
      set.reference_images = js.at("reference_images").get<std::vector<std::string>>();
      set.query_images = js.at("query_images").get<std::vector<std::string>>();
      set.ground_truth = js.at("ground_truth").get<std::string>();
      set.tolerance = js.at("tolerance").get<long long>();
      set.split = js.at("split").get<double>();
      set.min_gap = js.at("min_gap").get<std::size_t>();
      set.choose_frames = js.at("choose_frames").get<std::size_t>();
      set.skip_queries = js.at("skip_queries").get<std::size_t>();
      if (js.contains("fixed"))  // a list written before tune --fixed: none
        for (const auto& [setting, value] : js.at("fixed").items())
          set.fixed.emplace_back(setting, value.get<std::string>());
      set.choose_queries();  // a split that leaves a part empty
      s.sets.push_back(std::move(set));
    }
    if (s.sets.empty()) throw std::invalid_argument("no calibration set");
    s.base =
        parse_ini_config(j.at("base_config").get<std::string>(), "the trials file's base_config");
    s.base_label = j.at("base_label").get<std::string>();
    s.default_frontend = j.at("default_frontend").get<std::string>();
    if (j.contains("objective")) {  // a list written before the map objective: the view's
      s.objective.map = j.at("objective").at("map").get<bool>();
      s.objective.min_map_precision = j.at("objective").at("min_map_precision").get<double>();
      s.objective.worst_set = j.at("objective").value("worst_set", false);
      s.objective.validate();
    }
    for (const json& a : j.at("space"))
      s.space.axes.push_back(
          {a.at("setting").get<std::string>(), a.at("values").get<std::vector<std::string>>()});
    return s;
  } catch (const json::exception& e) {
    throw SearchSpaceError(std::string("trials file: ") + e.what());
  } catch (const ConfigError& e) {
    throw SearchSpaceError(std::string("trials file: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw SearchSpaceError(std::string("trials file: ") + e.what());
  }
}

json trial_result_json(const TrialResult& r) {
  json j = {{"index", r.index},
            {"label", r.label},
            {"frontend", r.frontend},
            {"error", r.error},
            {"seconds", r.seconds}};
  if (r.error.empty()) {
    j["choose"] = part_json(r.choose);
    j["report"] = part_json(r.report);
    if (r.choose_map && r.report_map) {
      j["choose_map"] = map_json(*r.choose_map);
      j["report_map"] = map_json(*r.report_map);
    }
  }
  if (!r.per_set.empty()) {
    json sets = json::array();
    for (const TrialResult& s : r.per_set) sets.push_back(trial_result_json(s));
    j["sets"] = sets;
  }
  return j;
}

TrialResult trial_result_from_json(const json& j) {
  try {
    TrialResult r;
    r.index = j.at("index").get<std::size_t>();
    r.label = j.at("label").get<std::string>();
    r.frontend = j.at("frontend").get<std::string>();
    r.error = j.at("error").get<std::string>();
    r.seconds = j.at("seconds").get<double>();
    if (j.contains("sets")) {
      // Several sets: the sum is recomputed from them (the record is the sets' curves).
      std::vector<TrialResult> per_set;
      for (const json& s : j.at("sets")) per_set.push_back(trial_result_from_json(s));
      TrialResult pooled = pool_trial_results(std::move(per_set));
      pooled.seconds = r.seconds;
      return pooled;
    }
    if (r.error.empty()) {
      r.choose = part_from_json(j.at("choose"));
      r.report = part_from_json(j.at("report"));
      r.report_at_chosen_threshold = r.report.at_fixed_threshold;
      if (j.contains("choose_map")) {
        r.choose_map = map_from_json(j.at("choose_map"));
        r.report_map = map_from_json(j.at("report_map"));
      }
    }
    return r;
  } catch (const json::exception& e) {
    throw SearchSpaceError(std::string("trial result: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw SearchSpaceError(std::string("trial result: ") + e.what());
  }
}

}  // namespace ratslam::tune
