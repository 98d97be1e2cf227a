#include "eval/eval_frontend.hpp"

#include <stdexcept>

#include "frontends/gist_eval_frontend.hpp"
#include "frontends/preprocessed_view_cells.hpp"
#include "frontends/semantic_eval_frontend.hpp"

namespace ratslam::eval {

std::vector<std::string> eval_frontend_names() {
  return {"raw", "hsi", "ft", "gist", "semantic", "semantic_nolabels"};
}

std::unique_ptr<EvalFrontEnd> make_eval_frontend(const std::string& name,
                                                 const SystemConfig& config) {
  // raw is the same template pipeline with no image stage in front of it.
  if (name == "raw" || name == "hsi" || name == "ft")
    return frontends::make_preprocessed_eval_frontend(name, config);
  if (name == "gist") return frontends::make_gist_eval_frontend();
  // The offline detectors (HOG people + OpenCV cascades): nothing to download.
  if (name == "semantic") return frontends::make_semantic_eval_frontend(config);
  // Ablation: the same view cells with no detector (SAD + the recent-template rule only).
  if (name == "semantic_nolabels") {
    detection::DetectorOptions none;
    none.kind = "none";
    return frontends::make_semantic_eval_frontend(config, none);
  }
  std::string valid;
  for (const auto& n : eval_frontend_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown front end '" + name + "' (valid: " + valid + ")");
}

}  // namespace ratslam::eval
