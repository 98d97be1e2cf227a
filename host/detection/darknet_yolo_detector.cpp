#include "detection/darknet_yolo_detector.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "common/parameter_check.hpp"

namespace ratslam::detection {
namespace {

void require_file(const std::string& path, const char* what) {
  if (path.empty()) throw std::runtime_error(std::string("no YOLO ") + what + " file given");
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(std::string("YOLO ") + what + " file '" + path + "' does not exist");
}

std::vector<std::string> read_names(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read YOLO names file '" + path + "'");
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) names.push_back(line);
  }
  if (names.empty()) throw std::runtime_error("YOLO names file '" + path + "' holds no names");
  return names;
}

// The network input size from the [net] section of the .cfg (width=, height=).
cv::Size read_input_size(const std::string& cfg) {
  std::ifstream in(cfg);
  std::string line;
  bool in_net = false;
  int width = 0, height = 0;
  while (std::getline(in, line)) {
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::string compact;
    for (char c : line)
      if (c != ' ' && c != '\t' && c != '\r') compact += c;
    if (compact.empty()) continue;
    if (compact.front() == '[') {
      if (in_net) break;
      in_net = compact == "[net]" || compact == "[network]";
      continue;
    }
    if (!in_net) continue;
    try {
      if (compact.rfind("width=", 0) == 0) width = std::stoi(compact.substr(6));
      if (compact.rfind("height=", 0) == 0) height = std::stoi(compact.substr(7));
    } catch (const std::exception&) {
      throw std::runtime_error("YOLO cfg '" + cfg + "': bad value in [net] line '" + compact + "'");
    }
  }
  if (width <= 0 || height <= 0)
    throw std::runtime_error("YOLO cfg '" + cfg + "' has no positive width/height in [net]");
  return {width, height};
}

}  // namespace

void YoloParams::validate() const {
  check_rule(!cfg_path.empty(), "yolo_cfg", "a Darknet .cfg file is required");
  check_rule(!weights_path.empty(), "yolo_weights", "a Darknet .weights file is required");
  check_rule(!names_path.empty(), "yolo_names", "a class names file is required");
  check_range("yolo_confidence_threshold", confidence_threshold, 0.0, 1.0);
  check_range("yolo_nms_threshold", nms_threshold, 0.0, 1.0);
}

DarknetYoloDetector::DarknetYoloDetector(const YoloParams& params)
    : params_((params.validate(), params)) {
  require_file(params_.cfg_path, "cfg");
  require_file(params_.weights_path, "weights");
  require_file(params_.names_path, "names");
  names_ = read_names(params_.names_path);
  input_size_ = read_input_size(params_.cfg_path);
  try {
    net_ = cv::dnn::readNetFromDarknet(params_.cfg_path, params_.weights_path);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot load the YOLO network '" + params_.cfg_path + "' / '" +
                             params_.weights_path + "': " + e.what());
  }
  if (net_.empty())
    throw std::runtime_error("cannot load the YOLO network '" + params_.cfg_path + "'");
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

std::vector<Detection> DarknetYoloDetector::detect(const cv::Mat& bgr, std::size_t) {
  if (bgr.empty() || bgr.depth() != CV_8U || bgr.channels() != 3)
    throw std::invalid_argument("DarknetYoloDetector: expected an 8-bit BGR image");
  // Darknet networks take RGB in [0, 1], stretched to the network size (no letterbox in v2).
  const cv::Mat blob = cv::dnn::blobFromImage(bgr, 1.0 / 255.0, input_size_, cv::Scalar(),
                                              /*swapRB=*/true, /*crop=*/false);
  net_.setInput(blob);
  std::vector<cv::Mat> outputs;
  net_.forward(outputs, net_.getUnconnectedOutLayersNames());
  cv::Mat rows;
  for (const cv::Mat& out : outputs) {
    const cv::Mat flat = out.reshape(1, static_cast<int>(out.total() / out.size[out.dims - 1]));
    if (flat.cols != static_cast<int>(names_.size()) + 5)
      throw std::runtime_error("YOLO network '" + params_.cfg_path + "' outputs " +
                               std::to_string(flat.cols - 5) + " classes but '" +
                               params_.names_path + "' names " + std::to_string(names_.size()));
    rows.push_back(flat);
  }
  return decode_region_output(rows, names_, bgr.size(), params_.confidence_threshold,
                              params_.nms_threshold);
}

std::vector<Detection> DarknetYoloDetector::decode_region_output(
    const cv::Mat& rows, const std::vector<std::string>& names, cv::Size image_size,
    double confidence_threshold, double nms_threshold) {
  if (rows.empty()) return {};
  if (rows.type() != CV_32F || rows.cols != static_cast<int>(names.size()) + 5)
    throw std::invalid_argument(
        "decode_region_output: rows must be CV_32F with 5 + classes columns");
  // Per class: candidate boxes and scores, for NMS within the class.
  std::map<int, std::vector<cv::Rect2d>> boxes;
  std::map<int, std::vector<float>> scores;
  const double W = image_size.width, H = image_size.height;
  for (int r = 0; r < rows.rows; ++r) {
    const float* row = rows.ptr<float>(r);
    int best = 0;
    for (int c = 1; c < static_cast<int>(names.size()); ++c)
      if (row[5 + c] > row[5 + best]) best = c;
    const float score = row[5 + best];
    if (!(score > confidence_threshold)) continue;
    const double w = row[2] * W, h = row[3] * H;
    boxes[best].emplace_back(row[0] * W - w / 2, row[1] * H - h / 2, w, h);
    scores[best].push_back(score);
  }
  std::vector<Detection> result;
  for (const auto& [cls, class_boxes] : boxes) {
    std::vector<int> keep;
    cv::dnn::NMSBoxes(class_boxes, scores[cls], static_cast<float>(confidence_threshold),
                      static_cast<float>(nms_threshold), keep);
    for (int k : keep) {
      const cv::Rect2d& b = class_boxes[k];
      result.push_back(
          {names[cls], b.x + b.width / 2, b.y + b.height / 2, b.width, b.height, scores[cls][k]});
    }
  }
  std::stable_sort(result.begin(), result.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  return result;
}

}  // namespace ratslam::detection
