// A generated route where single frames repeat but sequences do not: `textures` random block
// textures, and a route of `frames` frames each showing one of them, in an order where every
// texture appears several times (so every frame has identical twins elsewhere on the route) but
// every run of `unique_run` consecutive frames occurs only once. The query traversal shows the
// same route with small pixel noise. A single-frame nearest neighbour can only guess among the
// twins; a sequence of unique_run frames is unambiguous.
#pragma once

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace ratslam::test {

struct RepeatingRoute {
  std::vector<int> texture_of;      //!< texture shown at each frame
  std::vector<cv::Mat> references;  //!< 64x32 grey, noise-free
  std::vector<cv::Mat> queries;     //!< the same frames with noise in [-3, 3]
};

inline RepeatingRoute make_repeating_route(int frames = 60, int textures = 4, int unique_run = 6,
                                           unsigned seed = 7) {
  RepeatingRoute route;
  cv::RNG rng(seed);
  // Draw orders until every window of unique_run frames is unique and every texture repeats.
  for (int attempt = 0;; ++attempt) {
    if (attempt > 1000) throw std::logic_error("make_repeating_route: no unique order found");
    route.texture_of.assign(frames, 0);
    for (int& t : route.texture_of) t = rng.uniform(0, textures);
    std::set<std::vector<int>> windows;
    bool unique = true;
    for (int f = 0; f + unique_run <= frames && unique; ++f)
      unique = windows
                   .insert(std::vector<int>(route.texture_of.begin() + f,
                                            route.texture_of.begin() + f + unique_run))
                   .second;
    std::vector<int> uses(textures, 0);
    for (int t : route.texture_of) ++uses[t];
    bool repeats = true;
    for (int u : uses) repeats = repeats && u >= 2;
    if (unique && repeats) break;
  }
  std::vector<cv::Mat> texture(textures);
  for (cv::Mat& t : texture) {
    cv::Mat blocks(4, 8, CV_8UC1);
    rng.fill(blocks, cv::RNG::UNIFORM, 0, 256);
    cv::resize(blocks, t, cv::Size(64, 32), 0, 0, cv::INTER_NEAREST);
  }
  for (int f = 0; f < frames; ++f) {
    const cv::Mat& image = texture[route.texture_of[f]];
    route.references.push_back(image.clone());
    cv::Mat noise(image.size(), CV_16SC1), noisy;
    rng.fill(noise, cv::RNG::UNIFORM, -3, 4);
    image.convertTo(noisy, CV_16SC1);
    noisy += noise;
    noisy.convertTo(noisy, CV_8UC1);
    route.queries.push_back(noisy);
  }
  return route;
}

//! Saves the route as folders `reference` and `query` under root (frame%03d.png) and a
//! correspondence table ground_truth.csv (index,reference,query). Returns the three paths.
struct SavedRoute {
  std::string reference, query, ground_truth;
};
inline SavedRoute save_repeating_route(const RepeatingRoute& route,
                                       const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  SavedRoute s{(root / "reference").string(), (root / "query").string(),
               (root / "ground_truth.csv").string()};
  fs::create_directories(s.reference);
  fs::create_directories(s.query);
  std::ofstream gt(s.ground_truth);
  gt << "index,reference,query\n";
  for (std::size_t f = 0; f < route.references.size(); ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame%03zu.png", f);
    cv::imwrite((fs::path(s.reference) / name).string(), route.references[f]);
    cv::imwrite((fs::path(s.query) / name).string(), route.queries[f]);
    gt << f << ",reference/" << name << ",query/" << name << "\n";
  }
  return s;
}

}  // namespace ratslam::test
