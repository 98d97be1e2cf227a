// ratslam.tune: `ratslam tune` from Python, on this machine's cores or on a Dask cluster
// (client=...): the trials go to the cluster as calls of a picklable TuneTrials (the spec's JSON
// and a trial index in, the trial result's JSON out), the pick and the outputs stay here.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "config/ini_config.hpp"
#include "io/frame_source.hpp"
#include "io/output_folder.hpp"
#include "tune/calibration.hpp"
#include "tune/sequence_calibration.hpp"
#include "tune/tune_report.hpp"
#include "tune/tune_spec.hpp"

namespace ratslam::python {
namespace py = pybind11;

namespace {

// One trial of a spec by index: what a Dask worker runs. Pickles as the spec's JSON.
class TuneTrials {
 public:
  explicit TuneTrials(std::string spec_text)
      : text_(std::move(spec_text)), spec_(tune::spec_from_json(nlohmann::json::parse(text_))) {
    trials_ = tune::enumerate_trials(spec_.space, spec_.base, spec_.default_frontend);
  }
  std::size_t size() const { return trials_.size(); }
  std::string run(std::size_t k) const {
    if (k >= trials_.size())
      throw py::index_error("trial " + std::to_string(k) + " does not exist");
    py::gil_scoped_release release;
    return tune::trial_result_json(tune::run_trial(spec_.sets, trials_[k], spec_.base,
                                                   spec_.default_frontend, spec_.objective))
        .dump();
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  tune::TuneSpec spec_;
  std::vector<tune::Trial> trials_;
};

// A str ('' for none) or a list of str.
std::vector<std::string> string_list(const py::object& value, const char* name) {
  if (value.is_none()) return {};
  if (py::isinstance<py::str>(value)) {
    const auto s = value.cast<std::string>();
    return s.empty() ? std::vector<std::string>{} : std::vector<std::string>{s};
  }
  try {
    return value.cast<std::vector<std::string>>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(name) + " must be a str or a list of str");
  }
}

tune::TuneSpec make_spec(const py::object& reference, const py::object& query,
                         const py::object& images, const py::object& ground_truth,
                         const std::string& space, const std::string& config,
                         const std::string& preset, const std::string& frontend, double split,
                         const py::object& tolerance, std::size_t min_gap, bool same_queries,
                         const std::string& objective, double map_precision,
                         const std::string& pick, const py::object& fixed) {
  tune::CalibrationInputs in;
  in.reference_folders = string_list(reference, "reference");
  in.query_folders = string_list(query, "query");
  in.sequence_folders = string_list(images, "images");
  in.ground_truths = string_list(ground_truth, "ground_truth");
  if (py::isinstance<py::int_>(tolerance)) {
    if (tolerance.cast<long long>() >= 0) in.tolerances = {tolerance.cast<long long>()};
  } else {
    try {
      in.tolerances = tolerance.cast<std::vector<long long>>();
    } catch (const py::cast_error&) {
      throw py::type_error("tolerance must be an int or a list of int");
    }
  }
  in.fixed = string_list(fixed, "fixed");
  in.split = split;
  in.min_gap = min_gap;
  if (!config.empty() && !preset.empty())
    throw py::value_error("give config= or preset=, not both");
  tune::TuneSpec spec;
  spec.sets = tune::make_calibration_sets(in);  // std::invalid_argument: ValueError
  spec.base = tune::tune_base_config(config.empty()
                                         ? preset_config(preset.empty() ? "gardens_point" : preset)
                                         : load_ini_config(config));
  spec.base_label = config.empty() ? (preset.empty() ? "gardens_point" : preset) : config;
  spec.default_frontend = frontend;
  // std::invalid_argument: ValueError
  spec.objective = tune::make_tune_objective(objective, map_precision, pick);
  spec.space = space.empty() ? tune::default_search_space() : tune::load_search_space(space);
  tune::prepare_tune_trials(spec, same_queries);
  return spec;
}

}  // namespace

void bind_tune(py::module_& m) {
  py::class_<TuneTrials>(m, "TuneTrials",
                         "The trials of a tuning spec (JSON); calling it with k runs trial k and "
                         "returns its result as JSON. Picklable (what ratslam.tune sends to Dask).")
      .def(py::init<std::string>(), py::arg("spec_json"))
      .def("__len__", &TuneTrials::size)
      .def("__call__", &TuneTrials::run, py::arg("k"))
      .def(py::pickle(
          [](const TuneTrials& t) { return py::make_tuple(t.text()); },
          [](const py::tuple& state) { return TuneTrials(state[0].cast<std::string>()); }));
  m.def(
      "tune",
      [](const py::object& reference, const py::object& query, const py::object& ground_truth,
         const std::string& out_dir, const std::string& space, const std::string& config,
         const std::string& preset, const std::string& frontend, double split,
         const py::object& tolerance, const py::object& client, bool overwrite,
         const py::object& images, std::size_t min_gap, bool same_queries,
         const std::string& objective, double map_precision, const std::string& pick,
         const py::object& fixed) {
        const tune::TuneSpec spec = make_spec(reference, query, images, ground_truth, space, config,
                                              preset, frontend, split, tolerance, min_gap,
                                              same_queries, objective, map_precision, pick, fixed);
        const std::vector<tune::Trial> trials =
            tune::enumerate_trials(spec.space, spec.base, spec.default_frontend);
        OutputFolder folder(out_dir, tune::tune_output_files(), overwrite);
        std::vector<tune::TrialResult> results;
        if (client.is_none()) {
          py::gil_scoped_release release;
          results =
              tune::run_trials(spec.sets, trials, spec.base, spec.default_frontend, spec.objective);
        } else {
          const py::object runner = py::cast(TuneTrials(tune::spec_json(spec).dump()));
          py::list ks;
          for (std::size_t k = 0; k < trials.size(); ++k) ks.append(k);
          const py::object futures = client.attr("map")(runner, ks, py::arg("pure") = false);
          for (const py::handle text : client.attr("gather")(futures))
            results.push_back(
                tune::trial_result_from_json(nlohmann::json::parse(text.cast<std::string>())));
        }
        const std::size_t chosen = tune::pick_trial(results, spec.objective);
        tune::write_tune_outputs(folder.path().string(), spec, results, chosen, 0.0);
        folder.commit();
        nlohmann::json summary = {
            {"chosen_trial", results[chosen].index},
            {"chosen_frontend", results[chosen].frontend},
            {"chosen_settings", results[chosen].label},
            {"chosen_threshold", results[chosen].choose.summary.threshold_at_best_f1},
            {"choose_best_f1", results[chosen].choose.summary.best_f1},
            {"report_f1_at_chosen_threshold", results[chosen].report_at_chosen_threshold.f1},
            {"tied_trials", tune::tied_trials(results, chosen, spec.objective).size()},
            {"trials", trials.size()},
            {"objective", spec.objective.objective_name()},
            {"pick", spec.objective.pick_name()}};
        if (results[chosen].choose_map && results[chosen].report_map) {
          summary["choose_map_localised"] = results[chosen].choose_map->localised_fraction();
          summary["choose_map_precision"] = results[chosen].choose_map->precision();
          summary["report_map_localised"] = results[chosen].report_map->localised_fraction();
          summary["report_map_precision"] = results[chosen].report_map->precision();
        }
        return py::module_::import("json").attr("loads")(summary.dump());
      },
      py::arg("reference"), py::arg("query"), py::arg("ground_truth"), py::arg("out_dir"),
      py::arg("space") = "", py::arg("config") = "", py::arg("preset") = "",
      py::arg("frontend") = "raw", py::arg("split") = 0.5, py::arg("tolerance") = -1,
      py::arg("client") = py::none(), py::arg("overwrite") = false, py::arg("images") = "",
      py::arg("min_gap") = 10, py::arg("same_queries") = false, py::arg("objective") = "view",
      py::arg("map_precision") = 0.95, py::arg("pick") = "pooled", py::arg("fixed") = py::none(),
      R"(`ratslam tune` from Python: search a space (space: INI/JSON file; '' the default) on a
reference and a query folder with ground truth (or, with reference = query = '' and images=, one
sequence that revisits itself, loops at least min_gap frames back, as `ratslam tune --images`;
each may be a list: several calibration sets scored as one, ground_truth and tolerance one or
one per set; same_queries: as --same-queries; objective 'view' or 'map' and map_precision: as
--objective and --map-precision; pick 'pooled' or 'worst-set': as --pick; fixed: a str or a
list of str, one for all sets or one per set, as --fixed), choose on the first `split` of the queries,
report on the rest, write chosen.ini, trials.csv, report.md, ... into out_dir. config / preset:
the base configuration (default preset gardens_point). client: a dask.distributed Client: the
trials run on its workers (each a TuneTrials call), the pick here, the same as without one.
Returns {'chosen_trial', 'chosen_frontend', 'chosen_settings', 'chosen_threshold', ...}.)");
}

}  // namespace ratslam::python
