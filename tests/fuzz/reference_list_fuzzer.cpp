// Fuzzes the per-query list CSV (`query_index,query_file,ref_indices`, VPR-Bench's ground truth
// converted by tools/vprbench_ground_truth.py) through LoopGroundTruth::load, onto a stream of
// four reference images then four query images, as `ratslam eval` and `match` load it.
// Contract: GroundTruthError, or a LoopGroundTruth whose every query answers without a crash,
// whose true references are all reference frames, and whose positives are the listed queries.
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

constexpr std::size_t kReferences = 4;

std::vector<FrameOrigin> reference_then_query_frames() {
  std::vector<FrameOrigin> frames;
  for (std::size_t i = 0; i < kReferences; ++i)
    frames.push_back({0, "ref", std::to_string(i) + ".jpg"});
  for (std::size_t i = 0; i < 4; ++i) frames.push_back({1, "query", std::to_string(i) + ".jpg"});
  return frames;
}

void query_everything(const LoopGroundTruth& truth) {
  std::size_t positives = 0;
  for (std::size_t q = 0; q < truth.frames(); ++q) {
    if (truth.has_true_place(q)) {
      ++positives;
      if (q < kReferences) std::abort();  // a reference never has a true place of its own
    }
    for (std::size_t r = 0; r < truth.frames(); ++r) {
      if (!truth.counts(q, r)) continue;
      if (r >= kReferences) std::abort();  // only references are candidates
      (void)truth.correct(q, r);
    }
  }
  if (positives != truth.positives()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static ratslam::fuzz::FuzzInputFile csv(".csv");
  // The header is given, so that the fuzzer spends its time on the rows.
  std::string text = "query_index,query_file,ref_indices\n";
  text.append(reinterpret_cast<const char*>(data), size);
  try {
    const std::string& path =
        csv.write(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
    const long long tolerance = size > 0 ? data[0] % 3 : 0;
    query_everything(LoopGroundTruth::load(path, reference_then_query_frames(), tolerance, 0));
  } catch (const GroundTruthError&) {
  }
  return 0;
}
