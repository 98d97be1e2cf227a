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

#include "common/text_fields.hpp"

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

//! A fixed list of image files, decoded on demand.
class ImageFileSource : public FrameSource {
 public:
  //! segments[i]: the folder index of files[i] (empty: all 0).
  ImageFileSource(std::vector<std::string> files, std::vector<std::size_t> segments = {})
      : files_(std::move(files)), segments_(std::move(segments)) {}

  bool next(Frame& frame) override {
    if (pos_ >= files_.size()) return false;
    const std::string& path = files_[pos_];
    frame.image = read_image(path);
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

cv::Mat read_image(const std::string& path) {
  // IMREAD_ANYCOLOR keeps grey images single-channel and gives BGR otherwise; without
  // IMREAD_ANYDEPTH the result is always 8-bit, and alpha channels are dropped.
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    throw InputError("cannot decode image '" + path + "': " + e.what());
  }
  if (image.empty()) throw InputError("cannot read or decode image '" + path + "'");
  return image;
}

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (da && db) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare the numbers without converting (runs may exceed 64 bits): skip leading zeros,
      // then a longer run is larger, then digit by digit.
      std::size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.compare(is, ie - is, b, js, je - js);
      if (c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;  // same value: "1" before "01"
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

std::vector<std::string> list_image_folder(const std::string& folder) {
  std::error_code ec;
  const fs::path dir(folder);
  if (!fs::exists(dir, ec)) throw InputError("image folder '" + folder + "' does not exist");
  if (!fs::is_directory(dir, ec)) throw InputError("'" + folder + "' is not a folder");
  std::vector<std::string> names;
  fs::directory_iterator it(dir, ec);
  if (ec) throw InputError("cannot list image folder '" + folder + "': " + ec.message());
  for (const auto& entry : it) {
    // is_regular_file follows symlinks, so linked images are accepted.
    if (entry.is_regular_file(ec) && has_image_extension(entry.path()))
      names.push_back(entry.path().filename().string());
  }
  if (names.empty()) throw InputError("no images in folder '" + folder + "'");
  // Directory order is unspecified; datasets number their frames in the file name.
  std::sort(names.begin(), names.end(), natural_less);
  std::vector<std::string> paths;
  for (const auto& n : names) paths.push_back((dir / n).string());
  return paths;
}

std::unique_ptr<FrameSource> open_image_folders(const std::vector<std::string>& folders) {
  if (folders.empty()) throw InputError("no image folder given");
  std::vector<std::string> files;
  std::vector<std::size_t> segments;
  for (std::size_t s = 0; s < folders.size(); ++s) {
    for (std::string& path : list_image_folder(folders[s])) {
      files.push_back(std::move(path));
      segments.push_back(s);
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
    const std::string line = trim_whitespace(raw);  // also drops the CR of CRLF files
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
