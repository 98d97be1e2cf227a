// sequence_index_recall: how often an index design puts the true place among its K candidates
// (docs/results.md, "Indexed against exhaustive search"). Not a benchmark: a measurement program
// over two image folders whose frame i shows the same place (Nordland, Gardens Point), run as
//   sequence_index_recall <reference folder> <query folder> <frontend> <config.ini | preset>
// It encodes both with the front end's sequence descriptor, makes every frame's index vector
// under each design (sequence_index_vector.hpp: cells, running z-scores over the stream's last M
// frames, reference then query as one online run; squared L2, or cosine distance of unit
// vectors), and ranks every stored end (the reference's, and the query traversal's own older than
// 50 frames, as online) by the exact distance of the last F frames summed (no approximation: the
// index can only do worse). For each design, F and K it prints the share of queries (from the
// 20th on) with a candidate within +-W = 20 of the true place (the search then scores the true
// end) and the top candidate within 2.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "config/ini_config.hpp"
#include "io/frame_source.hpp"
#include "registry/frontend_registry.hpp"
#include "sequence_matching/sequence_index_vector.hpp"

namespace sm = ratslam::sequence_matching;

namespace {

std::vector<sm::FrameDescriptor> encode(const std::string& folder,
                                        const sm::FrameDescriptorEncoder& encoder) {
  std::vector<sm::FrameDescriptor> out;
  for (const std::string& path : ratslam::list_image_folder(folder))
    out.push_back(encoder.encode(ratslam::read_image(path), ratslam::ChannelOrder::kBGR));
  return out;
}

struct Design {
  std::string name;
  sm::IndexVectorParams params;
};

void measure(const Design& design, const sm::DescriptorLayout& layout,
             const std::vector<sm::FrameDescriptor>& reference,
             const std::vector<sm::FrameDescriptor>& query) {
  sm::IndexVectorMaker maker(layout, design.params);
  std::vector<std::vector<float>> ref_vectors, query_vectors;
  for (const auto& d : reference) ref_vectors.push_back(maker.next(d));
  for (const auto& d : query) query_vectors.push_back(maker.next(d));
  const std::size_t nr = ref_vectors.size(), nq = query_vectors.size();
  // Online the query also meets its own traversal's frames older than exclude_recent (50):
  // stored entries nr .. nr + nq - 1 (never the true place).
  std::vector<std::vector<float>> stored = ref_vectors;
  stored.insert(stored.end(), query_vectors.begin(), query_vectors.end());
  const std::size_t ns = stored.size();
  std::vector<float> frame_distance(nq * ns);
  for (std::size_t i = 0; i < nq; ++i)
    for (std::size_t j = 0; j < ns; ++j) {
      const float* a = query_vectors[i].data();
      const float* b = stored[j].data();
      const std::size_t n = query_vectors[i].size();
      frame_distance[i * ns + j] = design.params.unit ? sm::index_vector_cosine_distance(a, b, n)
                                                      : sm::index_vector_distance(a, b, n);
    }
  const std::size_t first = 19;
  for (int frames : {1, 10, 20}) {
    std::vector<int> ks = {1, 10, 20, 50, 100, 200};
    std::vector<std::size_t> within_window(ks.size(), 0);
    std::size_t top_correct = 0, queries = 0;
    std::vector<std::pair<float, std::size_t>> ranked;
    for (std::size_t i = first; i < nq && i < nr; ++i) {
      ranked.clear();
      for (std::size_t j = static_cast<std::size_t>(frames - 1); j < nr + i; ++j) {
        if (j >= nr && j + 50 > nr + i) break;
        float sum = 0.0f;
        for (int f = 0; f < frames; ++f) sum += frame_distance[(i - f) * ns + (j - f)];
        ranked.emplace_back(sum, j);
      }
      std::partial_sort(ranked.begin(), ranked.begin() + std::min<std::size_t>(200, ranked.size()),
                        ranked.end());
      ++queries;
      const auto near = [&](std::size_t j, std::size_t w) { return (j > i ? j - i : i - j) <= w; };
      if (near(ranked[0].second, 2)) ++top_correct;
      for (std::size_t k = 0; k < ks.size(); ++k)
        for (int c = 0; c < ks[k] && c < static_cast<int>(ranked.size()); ++c)
          if (near(ranked[static_cast<std::size_t>(c)].second, 20)) {
            ++within_window[k];
            break;
          }
    }
    std::printf("%-28s F=%2d top1(+-2)=%.3f", design.name.c_str(), frames,
                static_cast<double>(top_correct) / queries);
    for (std::size_t k = 0; k < ks.size(); ++k)
      std::printf(" K%d=%.3f", ks[k], static_cast<double>(within_window[k]) / queries);
    std::printf("\n");
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s reference_folder query_folder frontend config.ini|preset\n",
                 argv[0]);
    return 2;
  }
  const std::string config_arg = argv[4];
  const ratslam::SystemConfig config = std::filesystem::exists(config_arg)
                                           ? ratslam::load_ini_config(config_arg)
                                           : ratslam::preset_config(config_arg);
  const auto encoder = sm::make_frame_descriptor_encoder(argv[3], config);
  const auto reference = encode(argv[1], *encoder);
  const auto query = encode(argv[2], *encoder);
  std::vector<Design> designs;
  for (int cell : {8, 4, 2}) {
    for (int m : {0, 20, 50, 200}) {
      Design d;
      d.params.cell = cell;
      d.params.zscore_frames = m;
      d.name = "cell" + std::to_string(cell) + " M" + std::to_string(m);
      designs.push_back(d);
      d.params.unit = true;
      d.name += " cosine";  // unit vectors, 1 - a.b
      designs.push_back(d);
    }
  }
  for (const Design& d : designs) measure(d, encoder->layout(), reference, query);
  return 0;
}
