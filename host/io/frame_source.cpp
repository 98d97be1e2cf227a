// Frame sources: image folders, image lists and videos. File lists are built and checked when the
// source is opened (so a bad path fails before any processing); images are decoded lazily in
// next(), one at a time, to keep memory flat on long datasets.
#include "io/frame_source.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <utility>

namespace ratslam {
namespace {

namespace fs = std::filesystem;

bool has_image_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  static const char* const kExtensions[] = {".png", ".jpg",  ".jpeg", ".bmp",
                                            ".tif", ".tiff", ".ppm",  ".pgm"};
  return std::find(std::begin(kExtensions), std::end(kExtensions), ext) != std::end(kExtensions);
}

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n\f\v";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

//! A fixed list of image files, decoded on demand.
class ImageFileSource : public FrameSource {
 public:
  //! segments[i]: the folder index of files[i] (empty: all 0).
  ImageFileSource(std::vector<std::string> files, std::vector<std::size_t> segments = {})
      : files_(std::move(files)), segments_(std::move(segments)) {}

  bool next(Frame& frame) override {
    if (pos_ >= files_.size()) return false;
    const std::string& path = files_[pos_];
    // IMREAD_ANYCOLOR keeps grey images single-channel and gives BGR otherwise; without
    // IMREAD_ANYDEPTH the result is always 8-bit, and alpha channels are dropped.
    cv::Mat image;
    try {
      image = cv::imread(path, cv::IMREAD_ANYCOLOR);
    } catch (const cv::Exception& e) {
      throw InputError("cannot decode image '" + path + "': " + e.what());
    }
    if (image.empty()) throw InputError("cannot read or decode image '" + path + "'");
    frame.image = std::move(image);
    frame.index = pos_;
    frame.name = path;
    frame.segment = segments_.empty() ? 0 : segments_[pos_];
    ++pos_;
    return true;
  }

  long long size() const override { return static_cast<long long>(files_.size()); }

 private:
  std::vector<std::string> files_;
  std::vector<std::size_t> segments_;
  std::size_t pos_ = 0;
};

class VideoSource : public FrameSource {
 public:
  explicit VideoSource(cv::VideoCapture capture) : capture_(std::move(capture)) {}

  bool next(Frame& frame) override {
    cv::Mat image;
    if (!capture_.read(image) || image.empty()) return false;
    frame.image = std::move(image);
    frame.index = pos_;
    frame.name = "video:" + std::to_string(pos_);
    ++pos_;
    return true;
  }

  long long size() const override { return -1; }

 private:
  cv::VideoCapture capture_;
  std::size_t pos_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_image_folders(const std::vector<std::string>& folders) {
  if (folders.empty()) throw InputError("no image folder given");
  std::vector<std::string> files;
  std::vector<std::size_t> segments;
  for (const auto& folder : folders) {
    std::error_code ec;
    const fs::path dir(folder);
    if (!fs::exists(dir, ec)) throw InputError("image folder '" + folder + "' does not exist");
    if (!fs::is_directory(dir, ec)) throw InputError("'" + folder + "' is not a folder");

    std::vector<fs::path> images;
    fs::directory_iterator it(dir, ec);
    if (ec) throw InputError("cannot list image folder '" + folder + "': " + ec.message());
    for (const auto& entry : it) {
      // is_regular_file follows symlinks, so linked images are accepted.
      if (entry.is_regular_file(ec) && has_image_extension(entry.path())) {
        images.push_back(entry.path());
      }
    }
    if (images.empty()) throw InputError("no images in folder '" + folder + "'");
    // Directory order is unspecified; datasets number their frames in the file name.
    std::sort(images.begin(), images.end(), [](const fs::path& a, const fs::path& b) {
      return a.filename().string() < b.filename().string();
    });
    for (const auto& p : images) {
      files.push_back(p.string());
      segments.push_back(static_cast<std::size_t>(&folder - folders.data()));
    }
  }
  return std::make_unique<ImageFileSource>(std::move(files), std::move(segments));
}

std::unique_ptr<FrameSource> open_image_list(const std::string& list_file) {
  std::ifstream in(list_file);
  if (!in) throw InputError("cannot read image list '" + list_file + "'");
  const fs::path base = fs::path(list_file).parent_path();

  std::vector<std::string> files;
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);  // also drops the CR of CRLF files
    if (line.empty() || line[0] == '#') continue;
    fs::path p(line);
    if (p.is_relative()) p = base / p;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      throw InputError(list_file + ":" + std::to_string(line_no) + ": image '" + p.string() +
                       "' does not exist");
    }
    files.push_back(p.string());
  }
  if (in.bad()) throw InputError("error while reading image list '" + list_file + "'");
  if (files.empty()) throw InputError("image list '" + list_file + "' names no images");
  return std::make_unique<ImageFileSource>(std::move(files));
}

std::unique_ptr<FrameSource> open_video(const std::string& path) {
  std::error_code ec;
  // A '%' path is an OpenCV image-sequence pattern ("frame_%05d.png"), not a file.
  if (path.find('%') == std::string::npos && !fs::is_regular_file(path, ec)) {
    throw InputError("video file '" + path + "' does not exist");
  }
  cv::VideoCapture capture;
  try {
    capture.open(path);
  } catch (const cv::Exception& e) {
    throw InputError("cannot open video '" + path + "': " + e.what());
  }
  if (!capture.isOpened()) throw InputError("cannot open video '" + path + "'");
  return std::make_unique<VideoSource>(std::move(capture));
}

}  // namespace ratslam
