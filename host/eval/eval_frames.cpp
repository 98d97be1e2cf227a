#include "eval/eval_frames.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace ratslam::eval {
namespace {

namespace fs = std::filesystem;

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
    cv::Mat image = read_image(f.path);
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

std::vector<EvalFrame> list_eval_frames(const std::vector<std::string>& folders) {
  if (folders.empty()) throw InputError("no image folders given");
  std::vector<EvalFrame> frames;
  for (std::size_t s = 0; s < folders.size(); ++s)
    for (const std::string& path : list_image_folder(folders[s]))
      frames.push_back(
          {path, FrameOrigin{s, folder_name(folders[s]), fs::path(path).filename().string()}});
  return frames;
}

std::unique_ptr<FrameSource> open_eval_frames(std::vector<EvalFrame> frames,
                                              Perturbation perturbation,
                                              std::size_t first_perturbed_segment) {
  return std::make_unique<EvalFrameSource>(std::move(frames), std::move(perturbation),
                                           first_perturbed_segment);
}

}  // namespace ratslam::eval
