#include "detection/detection_file_reader.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/text_fields.hpp"

namespace ratslam::detection {
namespace {

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw DetectionFileError("detections '" + path + "' line " + std::to_string(line) + ": " + what);
}

double parse_number(const std::string& path, std::size_t line, const std::string& field,
                    const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size())
    fail(path, line, field + " '" + text + "' is not a number");
  return value;
}

// Checks one box's values and appends it to its frame.
void add_box(const std::string& path, std::size_t line, double frame, Detection d,
             std::map<std::size_t, std::vector<Detection>>& out) {
  if (!(frame >= 0) || frame != std::floor(frame) || frame > 1e15)
    fail(path, line, "frame must be a non-negative integer");
  if (d.label.empty()) fail(path, line, "label is empty");
  if (!std::isfinite(d.x) || !std::isfinite(d.y)) fail(path, line, "x and y must be finite");
  if (!(d.width > 0) || !(d.height > 0) || !std::isfinite(d.width) || !std::isfinite(d.height))
    fail(path, line, "width and height must be positive and finite");
  if (!(d.score >= 0 && d.score <= 1)) fail(path, line, "score must be in [0, 1]");
  out[static_cast<std::size_t>(frame)].push_back(std::move(d));
}

void read_csv(const std::string& path, std::ifstream& in,
              std::map<std::size_t, std::vector<Detection>>& out) {
  static const std::vector<std::string> kColumns{"frame", "label", "x", "y", "width", "height"};
  std::string text;
  std::size_t line = 0;
  bool header = false, with_score = false;
  while (std::getline(in, text)) {
    ++line;
    const std::string trimmed = trim_whitespace(text);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    const std::vector<std::string> f = split_trimmed(trimmed, ',');
    if (!header) {
      std::vector<std::string> expected = kColumns;
      with_score = f.size() == 7;
      if (with_score) expected.push_back("score");
      if (f != expected) fail(path, line, "header must be frame,label,x,y,width,height[,score]");
      header = true;
      continue;
    }
    const std::size_t n = with_score ? 7 : 6;
    if (f.size() != n)
      fail(path, line,
           "expected " + std::to_string(n) + " fields, found " + std::to_string(f.size()));
    Detection d;
    d.label = f[1];
    d.x = parse_number(path, line, "x", f[2]);
    d.y = parse_number(path, line, "y", f[3]);
    d.width = parse_number(path, line, "width", f[4]);
    d.height = parse_number(path, line, "height", f[5]);
    if (with_score) d.score = parse_number(path, line, "score", f[6]);
    add_box(path, line, parse_number(path, line, "frame", f[0]), std::move(d), out);
  }
  if (!header) throw DetectionFileError("detections '" + path + "' has no header line");
}

double json_number(const std::string& path, std::size_t line, const nlohmann::json& row,
                   const char* key, bool required, double fallback) {
  const auto it = row.find(key);
  if (it == row.end()) {
    if (required) fail(path, line, std::string("missing \"") + key + "\"");
    return fallback;
  }
  if (!it->is_number()) fail(path, line, std::string("\"") + key + "\" is not a number");
  return it->get<double>();
}

void read_json_lines(const std::string& path, std::ifstream& in,
                     std::map<std::size_t, std::vector<Detection>>& out) {
  std::string text;
  std::size_t line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (trim_whitespace(text).empty()) continue;
    nlohmann::json row;
    try {
      row = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      fail(path, line, std::string("not valid JSON (") + e.what() + ")");
    }
    if (!row.is_object()) fail(path, line, "expected one JSON object per line");
    const auto label = row.find("label");
    if (label == row.end() || !label->is_string()) fail(path, line, "missing string \"label\"");
    Detection d;
    d.label = label->get<std::string>();
    d.x = json_number(path, line, row, "x", true, 0);
    d.y = json_number(path, line, row, "y", true, 0);
    d.width = json_number(path, line, row, "width", true, 0);
    d.height = json_number(path, line, row, "height", true, 0);
    d.score = json_number(path, line, row, "score", false, 1.0);
    add_box(path, line, json_number(path, line, row, "frame", true, 0), std::move(d), out);
  }
}

}  // namespace

std::map<std::size_t, std::vector<Detection>> read_detections_file(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(path))
    throw DetectionFileError("detections file '" + path + "' does not exist");
  std::ifstream in(path);
  if (!in) throw DetectionFileError("cannot read detections file '" + path + "'");
  const std::string ext = fs::path(path).extension().string();
  std::map<std::size_t, std::vector<Detection>> out;
  if (ext == ".csv")
    read_csv(path, in, out);
  else if (ext == ".jsonl" || ext == ".json")
    read_json_lines(path, in, out);
  else
    throw DetectionFileError("detections file '" + path +
                             "': unknown extension (use .csv, .jsonl or .json)");
  return out;
}

DetectionFileReader::DetectionFileReader(const std::string& path)
    : path_(path), boxes_(read_detections_file(path)) {}

std::vector<Detection> DetectionFileReader::detect(const cv::Mat&, std::size_t frame_index) {
  const auto it = boxes_.find(frame_index);
  return it == boxes_.end() ? std::vector<Detection>{} : it->second;
}

}  // namespace ratslam::detection
