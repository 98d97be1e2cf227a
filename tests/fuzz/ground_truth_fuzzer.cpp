// Fuzzes the loop-closure ground-truth readers through the file they are given, as `ratslam eval`
// does. The first byte picks the form, the rest is the file:
//   0: Gardens Point correspondence CSV, loaded onto a stream of two small traversals;
//   1: RTAB-Map pair list CSV, loaded onto a small sequence;
//   2: RTAB-Map matrix image (BMP), turned into a sequence of its size.
// Contract: GroundTruthError or a LoopGroundTruth whose queries (counts, correct,
// has_true_place, positives) all answer without a crash for every frame pair.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "eval/ground_truth.hpp"
#include "fuzz_input_file.hpp"

namespace {

using ratslam::eval::FrameOrigin;
using ratslam::eval::GroundTruthError;
using ratslam::eval::LoopGroundTruth;

// Two traversals ("day", "night") of four images each, as the seeds name them.
std::vector<FrameOrigin> traversal_frames() {
  std::vector<FrameOrigin> frames;
  const char* folders[] = {"day", "night"};
  for (std::size_t s = 0; s < 2; ++s)
    for (int i = 0; i < 4; ++i)
      frames.push_back({s, folders[s], "Image00" + std::to_string(i) + ".jpg"});
  return frames;
}

std::vector<FrameOrigin> sequence_frames() {
  std::vector<FrameOrigin> frames;
  for (int i = 1; i <= 8; ++i) frames.push_back({0, "rgb", std::to_string(i) + ".jpg"});
  return frames;
}

void query_everything(const LoopGroundTruth& truth) {
  std::size_t positives = 0;
  for (std::size_t q = 0; q < truth.frames(); ++q) {
    if (truth.has_true_place(q)) ++positives;
    for (std::size_t r = 0; r < truth.frames(); ++r)
      if (truth.counts(q, r)) (void)truth.correct(q, r);
  }
  if (positives != truth.positives()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // OpenCV's decoders accept images up to 2^30 pixels by default; a ground-truth matrix of more
  // than 1024 x 1024 frames is not needed to reach every branch, and larger ones only spend the
  // fuzzer's memory limit.
  setenv("OPENCV_IO_MAX_IMAGE_PIXELS", "1048576", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const unsigned form = data[0] % 3;
  static ratslam::fuzz::FuzzInputFile csv(".csv");
  static ratslam::fuzz::FuzzInputFile bmp(".bmp");
  try {
    if (form == 0) {
      const std::string& path = csv.write(data + 1, size - 1);
      query_everything(LoopGroundTruth::load(path, traversal_frames(), -1, 0));
    } else if (form == 1) {
      const std::string& path = csv.write(data + 1, size - 1);
      query_everything(LoopGroundTruth::load(path, sequence_frames(), 1, 2));
    } else {
      const std::string& path = bmp.write(data + 1, size - 1);
      std::size_t n = 0;
      auto pairs = ratslam::eval::read_loop_matrix(path, &n);
      if (n > 256) return 0;  // the all-pairs queries below are O(n^2) each
      query_everything(LoopGroundTruth::sequence(n, std::move(pairs), 2, 1));
    }
  } catch (const GroundTruthError&) {
  }
  return 0;
}
