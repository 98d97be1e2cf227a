#include "registry/frontend_registry.hpp"

#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <utility>

#include "eval/gist_eval_frontend.hpp"
#include "eval/preprocessed_eval_frontend.hpp"
#include "eval/semantic_eval_frontend.hpp"
#include "eval/sequence_eval_frontend.hpp"
#include "frontends/gsom_view_cells.hpp"
#include "frontends/preprocessed_view_cells.hpp"
#include "frontends/semantic_store_settings.hpp"
#include "sequence_matching/sequence_view_cells.hpp"

namespace ratslam {
namespace {

using sequence_matching::FrameDescriptorEncoder;

// An image-stage front end (raw, hsi, ft): `stage` (empty: none) before OpenRatSLAM's templates.
using StageMaker = std::function<frontends::Preprocessor(const SystemConfig&)>;

FrontEndEntry template_front_end(std::string name, std::string help, StageMaker stage) {
  FrontEndEntry e;
  e.name = name;
  e.help = std::move(help);
  e.view_cell_kind = "templates";
  e.make_view_cells = [stage](const ViewCellsRequest& r) -> std::unique_ptr<ViewCells> {
    auto backend = r.backend();
    if (!stage) return std::make_unique<TemplateViewCells>(r.config.view, backend);
    return std::make_unique<frontends::PreprocessedViewCells>(stage(r.config), r.config.view,
                                                              backend);
  };
  e.make_frame_descriptor_encoder = [stage](const SystemConfig& c) {
    return sequence_matching::make_template_descriptor_encoder(stage ? stage(c) : nullptr, c.view);
  };
  // raw is the same template pipeline with no image stage in front of it.
  e.make_eval_frontend = [name, stage](const SystemConfig& config) {
    eval::PreprocessorMaker make = [stage](const SystemConfig& c) -> frontends::Preprocessor {
      if (stage) return stage(c);
      return [](const cv::Mat& bgr) { return bgr; };
    };
    return eval::make_preprocessed_eval_frontend(name, std::move(make), config);
  };
  return e;
}

FrontEndEntry gist_front_end() {
  FrontEndEntry e;
  e.name = "gist";
  e.help = "Gist + GSOM view cells instead of the templates";
  e.view_cell_kind = "gsom";
  e.make_view_cells = [](const ViewCellsRequest& r) -> std::unique_ptr<ViewCells> {
    auto backend = r.backend();
    return std::make_unique<frontends::GsomViewCells>(frontends::GsomParams{}, backend);
  };
  e.make_frame_descriptor_encoder = [](const SystemConfig&) {
    return sequence_matching::make_gist_descriptor_encoder(frontends::GsomParams{}.gist);
  };
  e.make_eval_frontend = [](const SystemConfig&) { return eval::make_gist_eval_frontend(); };
  return e;
}

FrontEndEntry semantic_front_end() {
  FrontEndEntry e;
  e.name = "semantic";
  e.help = "semantic-pixel templates (Deng et al. 2023) and objects on the map";
  e.view_cell_kind = "semantic";
  e.config_only = false;
  e.make_view_cells = [](const ViewCellsRequest& r) {
    return frontends::make_semantic_run_view_cells(r.options.semantic, r.config.view, r.backend);
  };
  e.make_localise_view_cells = [](const ViewCellsRequest& r, const std::string& stored) {
    return frontends::semantic_localise_view_cells(r.options.semantic_localise_detector, stored,
                                                   r.config.view, r.backend);
  };
  // The offline detectors (HOG people + OpenCV cascades): nothing to download.
  e.make_eval_frontend = [](const SystemConfig& config) {
    return eval::make_semantic_eval_frontend(config);
  };
  e.store_settings = [](const FrontEndOptions& o) {
    return frontends::format_semantic_store_settings(frontends::store_settings_of(o.semantic));
  };
  return e;
}

// Ablation, evaluation only: the semantic view cells with no detector (SAD + the
// recent-template rule only).
FrontEndEntry semantic_nolabels_front_end() {
  FrontEndEntry e;
  e.name = "semantic_nolabels";
  e.help = "the semantic view cells without a detector (ratslam eval only)";
  e.view_cell_kind = "semantic";
  e.config_only = false;
  e.make_eval_frontend = [](const SystemConfig& config) {
    detection::DetectorOptions none;
    none.kind = "none";
    return eval::make_semantic_eval_frontend(config, none);
  };
  return e;
}

std::vector<FrontEndEntry> make_registry() {
  std::vector<FrontEndEntry> r;
  // One entry per front end (docs/architecture.md, "Adding a front end").
  r.push_back(template_front_end("raw", "OpenRatSLAM's SAD templates", nullptr));
  r.back().system_view_cells = true;
  r.push_back(
      template_front_end("hsi", "HSI pre-processing (Wu et al. 2022), then the SAD templates",
                         [](const SystemConfig& c) { return frontends::hsi_preprocessor(c.hsi); }));
  r.push_back(template_front_end("ft", "frequency-tuned saliency, then the SAD templates",
                                 [](const SystemConfig&) { return frontends::ft_preprocessor(); }));
  r.push_back(gist_front_end());
  r.push_back(semantic_front_end());
  r.push_back(semantic_nolabels_front_end());
  return r;
}

const FrontEndEntry* find_registered(const std::string& name) {
  for (const FrontEndEntry& e : front_end_registry())
    if (e.name == name) return &e;
  return nullptr;
}

// "raw+gist": the sequence descriptors of every part, fused; the rest is the first part's.
std::unique_ptr<FrontEndEntry> make_fused_entry(const std::string& name) {
  const std::vector<std::string> parts = split_front_end_name(name);
  if (parts.size() < 2) return nullptr;
  std::set<std::string> seen;
  for (const std::string& p : parts) {
    const FrontEndEntry* e = find_registered(p);
    if (!e || !e->make_frame_descriptor_encoder || !seen.insert(p).second) return nullptr;
  }
  const FrontEndEntry& first = *find_registered(parts.front());
  auto e = std::make_unique<FrontEndEntry>(first);
  e->name = name;
  e->help = "fused sequence descriptors of " + join_front_end_names(parts, " and ");
  e->system_view_cells = false;
  for (const std::string& p : parts)
    e->config_only = e->config_only && find_registered(p)->config_only;
  e->fused_parts = parts;
  e->make_frame_descriptor_encoder = [parts](const SystemConfig& c) {
    std::vector<std::unique_ptr<FrameDescriptorEncoder>> encoders;
    for (const std::string& p : parts)
      encoders.push_back(find_registered(p)->make_frame_descriptor_encoder(c));
    return sequence_matching::make_fused_descriptor_encoder(std::move(encoders),
                                                            c.sequence.fusion_weights_of(parts));
  };
  return e;
}

}  // namespace

const std::vector<FrontEndEntry>& front_end_registry() {
  static const std::vector<FrontEndEntry> registry = make_registry();
  return registry;
}

std::vector<std::string> split_front_end_name(const std::string& name) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (;;) {
    const std::size_t plus = name.find('+', from);
    parts.push_back(name.substr(from, plus == std::string::npos ? std::string::npos : plus - from));
    if (plus == std::string::npos) return parts;
    from = plus + 1;
  }
}

const FrontEndEntry* find_front_end(const std::string& name) {
  if (name.find('+') == std::string::npos) return find_registered(name);
  // Fused entries are made on first use; the map keeps them (and their addresses) for good.
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<FrontEndEntry>> fused;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = fused.find(name);
  if (it == fused.end()) it = fused.emplace(name, make_fused_entry(name)).first;
  return it->second.get();
}

std::vector<std::string> front_end_names(const std::function<bool(const FrontEndEntry&)>& has) {
  std::vector<std::string> names;
  for (const FrontEndEntry& e : front_end_registry())
    if (has(e)) names.push_back(e.name);
  return names;
}

std::string join_front_end_names(const std::vector<std::string>& names, const std::string& last) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? last : ", ") + names[i];
  return text;
}

std::string front_end_option_help() {
  std::string help = "image front end:";
  const char* separator = " ";
  for (const FrontEndEntry& e : front_end_registry()) {
    if (!e.make_view_cells) continue;
    help += separator + e.name + ": " + e.help;
    separator = "; ";
  }
  return help;
}

bool needs_own_view_cells(const FrontEndEntry& entry, const SystemConfig& config) {
  return !entry.system_view_cells || config.sequence.enabled();
}

std::unique_ptr<ViewCells> make_front_end_view_cells(const FrontEndEntry& entry,
                                                     const ViewCellsRequest& request,
                                                     const std::string* stored_settings) {
  auto own = [&entry, stored_settings](const ViewCellsRequest& r) {
    if (stored_settings && entry.make_localise_view_cells)
      return entry.make_localise_view_cells(r, *stored_settings);
    return entry.make_view_cells(r);
  };
  if (!request.config.sequence.enabled()) {
    if (!entry.fused_parts.empty())
      throw std::invalid_argument("--frontend " + entry.name +
                                  " fuses sequence descriptors: it needs --sequence L");
    return own(request);
  }
  // Sequence view cells keep their descriptors in the same backend as the front end's cells.
  std::shared_ptr<engine::ComputeBackend> backend = request.backend();
  const ViewCellsRequest shared{request.config, [backend] { return backend; }, request.options};
  std::unique_ptr<ViewCells> cells = own(shared);
  return std::make_unique<sequence_matching::SequenceViewCells>(
      std::move(cells),
      sequence_matching::make_frame_descriptor_encoder(entry.name, request.config),
      request.config.sequence, std::move(backend));
}

}  // namespace ratslam

namespace ratslam::eval {

std::vector<std::string> eval_frontend_names() {
  return front_end_names([](const FrontEndEntry& e) { return bool(e.make_eval_frontend); });
}

std::unique_ptr<EvalFrontEnd> make_eval_frontend(const std::string& name,
                                                 const SystemConfig& config) {
  const FrontEndEntry* e = find_front_end(name);
  if (!e || !e->make_eval_frontend)
    throw std::invalid_argument("unknown front end '" + name +
                                "' (valid: " + join_front_end_names(eval_frontend_names()) + ")");
  if (!e->fused_parts.empty())
    throw std::invalid_argument("front end " + name +
                                " fuses sequence descriptors: evaluate it with --sequence L");
  return e->make_eval_frontend(config);
}

std::unique_ptr<EvalFrontEnd> make_sequence_eval_frontend(const std::string& name,
                                                          const SystemConfig& config) {
  const FrontEndEntry* e = find_front_end(name);
  if (e && !e->fused_parts.empty() && !e->make_eval_frontend)
    throw std::invalid_argument("front end " + name + ": its first part has no evaluation");
  // A fused front end's frames that no sequence decides go to its first part's front end.
  std::unique_ptr<EvalFrontEnd> inner = e && !e->fused_parts.empty()
                                            ? e->make_eval_frontend(config)
                                            : make_eval_frontend(name, config);
  EncoderMaker encoder = [name](const SystemConfig& c) {
    return sequence_matching::make_frame_descriptor_encoder(name, c);
  };
  return make_sequence_eval_frontend(name, std::move(inner), std::move(encoder), config);
}

}  // namespace ratslam::eval

namespace ratslam::sequence_matching {

std::vector<std::string> sequence_frontend_names() {
  return front_end_names(
      [](const FrontEndEntry& e) { return bool(e.make_frame_descriptor_encoder); });
}

std::unique_ptr<FrameDescriptorEncoder> make_frame_descriptor_encoder(const std::string& frontend,
                                                                      const SystemConfig& config) {
  const FrontEndEntry* e = find_front_end(frontend);
  if (!e || !e->make_frame_descriptor_encoder)
    throw std::invalid_argument(
        "sequence matching: front end '" + frontend +
        "' has no sequence descriptor (valid: " + join_front_end_names(sequence_frontend_names()) +
        "); fused: two or more of them joined by '+', e.g. raw+gist");
  return e->make_frame_descriptor_encoder(config);
}

}  // namespace ratslam::sequence_matching
