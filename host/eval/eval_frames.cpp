#include "eval/eval_frames.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace ratslam::eval {
namespace {

namespace fs = std::filesystem;

bool is_image(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* e : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm"})
    if (ext == e) return true;
  return false;
}

std::string folder_name(const std::string& folder) {
  fs::path p(folder);
  if (p.filename().empty()) p = p.parent_path();  // "dir/" -> "dir"
  return p.filename().string();
}

class EvalFrameSource final : public FrameSource {
 public:
  EvalFrameSource(std::vector<EvalFrame> frames, Perturbation perturbation, std::size_t first)
      : frames_(std::move(frames)), perturbation_(std::move(perturbation)), first_(first) {}

  bool next(Frame& frame) override {
    if (next_ >= frames_.size()) return false;
    const EvalFrame& f = frames_[next_];
    cv::Mat image;
    try {
      image = cv::imread(f.path, cv::IMREAD_ANYCOLOR);
    } catch (const cv::Exception& e) {
      throw InputError("cannot decode image '" + f.path + "': " + e.what());
    }
    if (image.empty()) throw InputError("cannot decode image '" + f.path + "'");
    if (!perturbation_.empty() && f.origin.segment >= first_)
      image = perturbation_.apply(image, next_);
    frame.image = image;
    frame.index = next_;
    frame.name = f.path;
    frame.segment = f.origin.segment;
    ++next_;
    return true;
  }

  long long size() const override { return static_cast<long long>(frames_.size()); }

 private:
  std::vector<EvalFrame> frames_;
  Perturbation perturbation_;
  std::size_t first_;
  std::size_t next_ = 0;
};

}  // namespace

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i]));
    const bool db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      std::size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare the digit runs as numbers: skip leading zeros, then length, then digits.
      std::size_t ia = i, jb = j;
      while (ia + 1 < ie && a[ia] == '0') ++ia;
      while (jb + 1 < je && b[jb] == '0') ++jb;
      if (ie - ia != je - jb) return ie - ia < je - jb;
      const int c = a.compare(ia, ie - ia, b, jb, je - jb);
      if (c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;  // "01" after "1"
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::vector<EvalFrame> list_eval_frames(const std::vector<std::string>& folders) {
  if (folders.empty()) throw InputError("no image folders given");
  std::vector<EvalFrame> frames;
  for (std::size_t s = 0; s < folders.size(); ++s) {
    const fs::path dir(folders[s]);
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw InputError("image folder '" + folders[s] + "' does not exist or is not a folder");
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.is_regular_file(ec) && is_image(entry.path()))
        names.push_back(entry.path().filename().string());
    if (ec) throw InputError("cannot list image folder '" + folders[s] + "': " + ec.message());
    if (names.empty()) throw InputError("no images in folder '" + folders[s] + "'");
    std::sort(names.begin(), names.end(), natural_less);
    for (const std::string& n : names)
      frames.push_back({(dir / n).string(), FrameOrigin{s, folder_name(folders[s]), n}});
  }
  return frames;
}

std::unique_ptr<FrameSource> open_eval_frames(std::vector<EvalFrame> frames,
                                              Perturbation perturbation,
                                              std::size_t first_perturbed_segment) {
  return std::make_unique<EvalFrameSource>(std::move(frames), std::move(perturbation),
                                           first_perturbed_segment);
}

}  // namespace ratslam::eval
