#include "frontends/semantic_store_settings.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace ratslam::frontends {
namespace {

std::string number(double v) {
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  out << v;
  return out.str();
}

double parse_number(const std::string& key, const std::string& value) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(v))
    throw std::invalid_argument("semantic front-end setting " + key + " = '" + value +
                                "' is not a finite number");
  return v;
}

long long parse_integer(const std::string& key, const std::string& value) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size())
    throw std::invalid_argument("semantic front-end setting " + key + " = '" + value +
                                "' is not an integer");
  return v;
}

// Every setting: its key, how it is written and how it is read back.
struct Field {
  const char* key;
  std::function<std::string(const SemanticStoreSettings&)> write;
  std::function<void(SemanticStoreSettings&, const std::string& key, const std::string& value)>
      read;
};

const std::vector<Field>& fields() {
  using S = SemanticStoreSettings;
  using V = const std::string&;
  static const std::vector<Field> f = {
      {"semantic_alpha", [](const S& s) { return number(s.params.alpha); },
       [](S& s, V k, V v) { s.params.alpha = parse_number(k, v); }},
      {"semantic_beta", [](const S& s) { return number(s.params.beta); },
       [](S& s, V k, V v) { s.params.beta = parse_number(k, v); }},
      {"semantic_coarse_threshold", [](const S& s) { return number(s.params.coarse_threshold); },
       [](S& s, V k, V v) { s.params.coarse_threshold = parse_number(k, v); }},
      {"semantic_recent_templates_excluded",
       [](const S& s) { return std::to_string(s.params.recent_templates_excluded); },
       [](S& s, V k, V v) {
         const long long n = parse_integer(k, v);
         if (n < 0 || n > std::numeric_limits<int>::max())
           throw std::invalid_argument("semantic front-end setting " + k + " = " + v +
                                       " is out of range");
         s.params.recent_templates_excluded = static_cast<int>(n);
       }},
      {"semantic_min_label_count",
       [](const S& s) { return std::to_string(s.params.min_label_count); },
       [](S& s, V k, V v) { s.params.min_label_count = parse_integer(k, v); }},
      {"placement_horizontal_fov_deg",
       [](const S& s) { return number(s.params.placement.horizontal_fov_deg); },
       [](S& s, V k, V v) { s.params.placement.horizontal_fov_deg = parse_number(k, v); }},
      {"placement_depth_scale_m",
       [](const S& s) { return number(s.params.placement.depth_scale_m); },
       [](S& s, V k, V v) { s.params.placement.depth_scale_m = parse_number(k, v); }},
      {"placement_min_depth_m", [](const S& s) { return number(s.params.placement.min_depth_m); },
       [](S& s, V k, V v) { s.params.placement.min_depth_m = parse_number(k, v); }},
      {"placement_max_depth_m", [](const S& s) { return number(s.params.placement.max_depth_m); },
       [](S& s, V k, V v) { s.params.placement.max_depth_m = parse_number(k, v); }},
      {"placement_cluster_tolerance_m",
       [](const S& s) { return number(s.params.placement.cluster_tolerance_m); },
       [](S& s, V k, V v) { s.params.placement.cluster_tolerance_m = parse_number(k, v); }},
      {"detector", [](const S& s) { return s.detector; }, [](S& s, V, V v) { s.detector = v; }},
      {"yolo_confidence", [](const S& s) { return number(s.yolo_confidence); },
       [](S& s, V k, V v) { s.yolo_confidence = parse_number(k, v); }},
      {"yolo_nms", [](const S& s) { return number(s.yolo_nms); },
       [](S& s, V k, V v) { s.yolo_nms = parse_number(k, v); }},
      {"depth_images", [](const S& s) { return std::string(s.depth_images ? "yes" : "no"); },
       [](S& s, V k, V v) {
         if (v != "yes" && v != "no")
           throw std::invalid_argument("semantic front-end setting " + k + " = '" + v +
                                       "' is not yes or no");
         s.depth_images = v == "yes";
       }},
  };
  return f;
}

}  // namespace

std::string format_semantic_store_settings(const SemanticStoreSettings& settings) {
  std::string text;
  for (const Field& f : fields()) text += std::string(f.key) + " = " + f.write(settings) + "\n";
  return text;
}

SemanticStoreSettings parse_semantic_store_settings(const std::string& text) {
  std::map<std::string, std::string> values;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::size_t eq = line.find(" = ");
    if (eq == std::string::npos)
      throw std::invalid_argument("semantic front-end settings: line '" + line +
                                  "' is not 'key = value'");
    values[line.substr(0, eq)] = line.substr(eq + 3);
  }
  SemanticStoreSettings s;
  for (const Field& f : fields()) {
    const auto it = values.find(f.key);
    if (it == values.end())
      throw std::invalid_argument(std::string("semantic front-end settings lack ") + f.key);
    f.read(s, f.key, it->second);
    values.erase(it);
  }
  if (!values.empty())
    throw std::invalid_argument("semantic front-end settings: unknown key " +
                                values.begin()->first);
  s.params.validate();
  return s;
}

}  // namespace ratslam::frontends
