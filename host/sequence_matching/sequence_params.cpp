// Validation of `[sequence]` and the engine parameters it gives.
#include "sequence_matching/sequence_params.hpp"

#include <cmath>
#include <string>

#include "common/parameter_check.hpp"
#include "common/text_fields.hpp"

namespace ratslam::sequence_matching {

namespace {

// fusion_weights as (name, weight) pairs; throws ParameterError naming the bad entry.
std::vector<std::pair<std::string, double>> parse_fusion_weights(const std::string& text) {
  std::vector<std::pair<std::string, double>> out;
  if (text.empty()) return out;
  for (const std::string& entry : split_trimmed(text, ',')) {
    const std::size_t colon = entry.find(':');
    const std::string name =
        colon == std::string::npos ? "" : trim_whitespace(entry.substr(0, colon));
    double weight = -1.0;
    const bool number = colon != std::string::npos &&
                        parse_whole_double(trim_whitespace(entry.substr(colon + 1)), weight);
    check_rule(!name.empty() && number && std::isfinite(weight) && weight >= 0.0,
               "sequence.fusion_weights",
               "entries are name:weight with a finite weight >= 0 (got '" + entry + "')");
    for (const auto& [seen, w] : out)
      check_rule(seen != name, "sequence.fusion_weights", "names '" + name + "' twice");
    out.emplace_back(name, weight);
  }
  return out;
}

}  // namespace

std::vector<double> SequenceParams::fusion_weights_of(const std::vector<std::string>& parts) const {
  const auto named = parse_fusion_weights(fusion_weights);
  if (named.empty()) return {};
  std::vector<double> out;
  double sum = 0.0;
  for (const std::string& part : parts) {
    double w = 1.0;
    for (const auto& [name, weight] : named)
      if (name == part) w = weight;
    out.push_back(w);
    sum += w;
  }
  check_rule(sum > 0.0, "sequence.fusion_weights",
             "weighs every part of the fused front end 0 (got '" + fusion_weights + "')");
  return out;
}

void SequenceParams::validate() const {
  check_range("sequence.length", length, 0, 1000);
  check_rule(std::isfinite(speed_min) && speed_min > 0.0, "sequence.speed_min",
             "must be > 0 (got " + std::to_string(speed_min) + ")");
  check_range("sequence.speed_max", speed_max, speed_min, 16.0);
  check_rule(std::isfinite(speed_step) && speed_step > 0.0, "sequence.speed_step",
             "must be > 0 (got " + std::to_string(speed_step) + ")");
  check_rule((speed_max - speed_min) / speed_step <= 1000.0, "sequence.speed_step",
             "gives more than 1000 speeds from speed_min to speed_max");
  check_range("sequence.enhancement_radius", enhancement_radius, 0, 100000);
  check_range("sequence.uniqueness_radius", uniqueness_radius, 0, 100000);
  check_rule(std::isfinite(uniqueness_threshold) && uniqueness_threshold >= 0.0,
             "sequence.uniqueness_threshold",
             "must be >= 0 (got " + std::to_string(uniqueness_threshold) + ")");
  check_rule(std::isfinite(map_uniqueness_threshold) && map_uniqueness_threshold >= 0.0,
             "sequence.map_uniqueness_threshold",
             "must be >= 0 (got " + std::to_string(map_uniqueness_threshold) + ")");
  check_rule(std::isfinite(map_uniqueness_threshold_other_traversal) &&
                 (map_uniqueness_threshold_other_traversal >= 0.0 ||
                  map_uniqueness_threshold_other_traversal == -1.0),
             "sequence.map_uniqueness_threshold_other_traversal",
             "must be >= 0, or -1 for map_uniqueness_threshold (got " +
                 std::to_string(map_uniqueness_threshold_other_traversal) + ")");
  check_range("sequence.exclude_recent", exclude_recent, 0, 100000000);
  check_rule(search == "exhaustive" || search == "indexed", "sequence.search",
             "must be exhaustive or indexed (got '" + search + "')");
  check_range("sequence.index_candidates", index_candidates, 1, 10000);
  check_range("sequence.index_window", index_window, 0, 10000);
  check_range("sequence.index_frames", index_frames, 0, 1000);
  check_range("sequence.index_cell", index_cell, 1, 64);
  check_range("sequence.index_zscore_frames", index_zscore_frames, 0, 100000);
  check_rule(index_localise_scan == "candidates" || index_localise_scan == "every",
             "sequence.index_localise_scan",
             "must be candidates or every (got '" + index_localise_scan + "')");
  parse_fusion_weights(fusion_weights);
  if (length > 0)
    check_rule(index_frames <= length, "sequence.index_frames",
               "must be <= sequence.length (" + std::to_string(length) + "), got " +
                   std::to_string(index_frames));
  check_range("sequence.start_length", start_length, 0, 100000);
  if (start_length != 0)
    check_rule(start_length >= 2, "sequence.start_length",
               "must be 0 (off) or at least 2 frames, got " + std::to_string(start_length));
  if (length > 0)
    check_rule(exclude_recent >= length, "sequence.exclude_recent",
               "must be >= sequence.length (" + std::to_string(length) + "), got " +
                   std::to_string(exclude_recent) +
                   " (a line's frames must not reach into the query's own): set it to " +
                   std::to_string(length) + " or more");
}

std::vector<double> SequenceParams::speeds() const {
  std::vector<double> out;
  for (int i = 0;; ++i) {
    const double v = speed_min + i * speed_step;
    if (v > speed_max + 1e-9 || i > 1000) break;
    out.push_back(v);
  }
  return out;
}

engine::SequenceSearchParams SequenceParams::search_params() const {
  engine::SequenceSearchParams p;
  p.length = length;
  p.speeds = speeds();
  p.enhancement_radius = enhancement_radius;
  p.uniqueness_radius = uniqueness_radius;
  return p;
}

}  // namespace ratslam::sequence_matching
