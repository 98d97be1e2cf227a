// ratslam.evaluate: `ratslam eval` from Python. Runs host/eval/evaluation (writing every output
// into out_dir, as the command does) and returns summary.json's document as a dict.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "config/ini_config.hpp"
#include "eval/threshold_sweep.hpp"
#include "pipeline/evaluation.hpp"
#include "registry/frontend_registry.hpp"

namespace ratslam::python {
namespace py = pybind11;

void bind_evaluation(py::module_& m) {
  // The front ends come from the registry (registry/frontend_registry.hpp), not a hand list.
  std::vector<std::string> frontends = eval::eval_frontend_names();
  for (std::string& f : frontends) f = "'" + f + "'";
  static const std::string doc =
      R"(Loop-closure precision/recall over a threshold sweep, as `ratslam eval` does.

images: image folders (traversals in order); ground_truth: correspondence CSV, pair CSV,
matrix image, per-query list CSV (query_index,query_file,ref_indices) or a folder with
database/ and queries/ (UTM in the file names); out_dir: where summary.json, pr_*.csv,
recall_at_n_*.csv, frames_*.csv and runs/ go;
presets / configs: parameter sets side by side (built-in names / INI files);
frontends: )" +
      join_front_end_names(frontends) +
      R"(; thresholds: 'a:b:n', 't1,t2,...' or a list of floats
('' : the default sweep); tolerance: places either side counted true (-1: 3 for traversals,
0 for one sequence); min_gap: one sequence, nearer matches not counted; perturb: e.g.
'noise:sigma=0.05,seed=3'; perturb_from: first perturbed traversal; full_runs: the full
RatSLAM run at each best threshold; sequence: L > 0 evaluates sequence view cells of length L
over each front end, sweeping the uniqueness threshold; recall_at: the N of Recall@N
('1,5,10,20'); positive_radius: UTM ground truth, metres within which a reference is true.

Returns summary.json as a dict: {'frames', 'positives', 'configs': [{'name', 'best_f1', ...,
'curve': [...]}], ...}.)";
  m.def(
      "evaluate",
      [](const std::vector<std::string>& images, const std::string& ground_truth,
         const std::string& out_dir, const std::vector<std::string>& presets,
         const std::vector<std::string>& configs, const std::vector<std::string>& frontends,
         const std::variant<std::string, std::vector<double>>& thresholds, long long tolerance,
         std::size_t min_gap, const std::string& perturb, std::size_t perturb_from, bool full_runs,
         int sequence, const std::string& recall_at, double positive_radius) {
        eval::EvalOptions options;
        options.image_folders = images;
        options.ground_truth = ground_truth;
        options.out_dir = out_dir;
        options.frontends = frontends;
        options.tolerance = tolerance;
        options.min_gap = min_gap;
        options.perturb = perturb;
        options.perturb_from_segment = perturb_from;
        options.full_runs = full_runs;
        if (sequence < 0)
          throw py::value_error("sequence must be >= 0, got " + std::to_string(sequence));
        options.sequence_length = sequence;
        options.recall_at = eval::parse_recall_at(recall_at);
        if (!(positive_radius > 0) || !std::isfinite(positive_radius))
          throw py::value_error("positive_radius must be a positive number of metres");
        options.positive_radius = positive_radius;
        for (const std::string& f : configs)
          options.configs.push_back({std::filesystem::path(f).stem().string(), load_ini_config(f)});
        for (const std::string& p : presets) options.configs.push_back({p, preset_config(p)});
        if (options.configs.empty()) throw py::value_error("give presets= or configs= (or both)");
        if (const auto* spec = std::get_if<std::string>(&thresholds)) {
          if (!spec->empty()) options.thresholds = eval::parse_thresholds(*spec);
        } else {
          options.thresholds = std::get<std::vector<double>>(thresholds);
        }
        std::string summary;
        {
          py::gil_scoped_release release;
          summary = eval::eval_summary_json(eval::run_evaluation(options)).dump();
        }
        return py::module_::import("json").attr("loads")(summary);
      },
      py::kw_only(), py::arg("images"), py::arg("ground_truth"), py::arg("out_dir"),
      py::arg("presets") = std::vector<std::string>{},
      py::arg("configs") = std::vector<std::string>{},
      py::arg("frontends") = std::vector<std::string>{"raw"}, py::arg("thresholds") = "",
      py::arg("tolerance") = -1, py::arg("min_gap") = 10, py::arg("perturb") = "",
      py::arg("perturb_from") = 0, py::arg("full_runs") = true, py::arg("sequence") = 0,
      py::arg("recall_at") = eval::kDefaultRecallAt,
      py::arg("positive_radius") = eval::kDefaultPositiveRadius, doc.c_str());
}

}  // namespace ratslam::python
