// The front end under `[sequence] search = indexed`: a frame the sequence does not decide is
// SAD-matched against the index's candidate templates only (SequenceViewCells::
// front_end_candidates, ViewCells::process_among). On a two-lap route of distinct places, where
// the sequence is made to decide nothing, the restricted front end makes the same templates and
// the same matches as one that scans every template, while reading far fewer of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "registry/frontend_registry.hpp"
#include "sequence_matching/block_look_frame.hpp"
#include "sequence_matching/sequence_view_cells.hpp"

namespace ratslam::sequence_matching {
namespace {

constexpr int kPlaces = 120;

// Two laps of kPlaces places, each its own look (no twins): lap 1's place p is template p.
std::vector<cv::Mat> distinct_two_laps() {
  std::vector<cv::Mat> frames;
  for (int lap = 0; lap < 2; ++lap)
    for (int p = 0; p < kPlaces; ++p) frames.push_back(test::block_look_frame(p, lap, p));
  return frames;
}

SystemConfig route_config() {
  SystemConfig c;
  c.view.template_x_size = 16;
  c.view.template_y_size = 8;
  c.view.vt_shift_match = 1;
  c.view.vt_step_match = 1;
  c.view.vt_match_threshold = 0.05;
  c.sequence.length = 10;
  c.sequence.enhancement_radius = 5;
  c.sequence.uniqueness_radius = 5;
  c.sequence.exclude_recent = 20;
  c.sequence.uniqueness_threshold = 1e6;  // the sequence never decides: the front end does
  c.sequence.search = "indexed";
  c.sequence.index_candidates = 3;  // 3 windows of +-3 ends: 21 of the 120 places at most
  c.sequence.index_window = 3;
  c.sequence.index_cell = 2;
  return c;
}

// The raw front end, told to ignore the candidates: what scanning every template decides.
class ScanEveryTemplate final : public ViewCells {
 public:
  ScanEveryTemplate(const ViewTemplateParams& p, std::shared_ptr<engine::ComputeBackend> b)
      : cells_(p, std::move(b)) {}
  ViewMatch process(const cv::Mat& image, ChannelOrder order) override {
    return cells_.process(image, order);
  }
  std::size_t size() const override { return cells_.size(); }
  ViewScanStatistics scan_statistics() const override { return cells_.scan_statistics(); }
  ViewMatch recognise(const cv::Mat& image, ChannelOrder order) override {
    return cells_.recognise(image, order);
  }
  ViewCellsState state(std::size_t first) const override { return cells_.state(first); }
  void restore(const ViewCellsState& state) override { cells_.restore(state); }

 private:
  TemplateViewCells cells_;
};

std::unique_ptr<SequenceViewCells> make_cells(const SystemConfig& c, bool restrict) {
  std::shared_ptr<engine::ComputeBackend> backend =
      engine::create_backend(engine::BackendKind::kCpu);
  std::unique_ptr<ViewCells> inner;
  if (restrict)
    inner = std::make_unique<TemplateViewCells>(c.view, backend);
  else
    inner = std::make_unique<ScanEveryTemplate>(c.view, backend);
  return std::make_unique<SequenceViewCells>(
      std::move(inner), make_frame_descriptor_encoder("raw", c), c.sequence, backend);
}

TEST(IndexedFrontEnd, CandidateScanDecidesAsTheFullScanWhereTheTrueTemplateIsACandidate) {
  const SystemConfig c = route_config();
  const std::vector<cv::Mat> frames = distinct_two_laps();
  auto restricted = make_cells(c, true);
  auto full = make_cells(c, false);
  int among = 0, revisits = 0;
  for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
    if (f == kPlaces) {  // lap 2 is another traversal: no sequence spans the seam
      restricted->begin_traversal();
      full->begin_traversal();
    }
    const ViewMatch a = restricted->process(frames[f], ChannelOrder::kBGR);
    const ViewMatch b = full->process(frames[f], ChannelOrder::kBGR);
    ASSERT_FALSE(a.sequence) << "frame " << f;
    const std::vector<int>& candidates = restricted->last_front_end_candidates();
    EXPECT_TRUE(full->last_front_end_candidates().empty());  // it cannot restrict
    if (!candidates.empty()) {
      ++among;
      EXPECT_TRUE(std::is_sorted(candidates.begin(), candidates.end()));
      EXPECT_LT(candidates.size(), restricted->size()) << "frame " << f;
      // The premise: the full scan's template is among the candidates (the index found the place).
      if (!b.is_new) {
        ASSERT_TRUE(std::binary_search(candidates.begin(), candidates.end(), b.id))
            << "frame " << f;
      }
    }
    ASSERT_EQ(a.id, b.id) << "frame " << f;
    ASSERT_EQ(a.is_new, b.is_new) << "frame " << f;
    // A match's error is the same SAD; a new template's is the best of fewer comparisons.
    if (b.is_new) {
      ASSERT_GE(a.error, b.error) << "frame " << f;
    } else {
      ASSERT_EQ(a.error, b.error) << "frame " << f;
    }
    ASSERT_EQ(a.frame, b.frame) << "frame " << f;
    if (f >= kPlaces) revisits += a.id == f - kPlaces;
  }
  EXPECT_EQ(restricted->size(), static_cast<std::size_t>(kPlaces));  // lap 2 made none
  EXPECT_GE(revisits, kPlaces - 1);  // every revisit at its place's template
  EXPECT_GE(among, 200);             // every searched frame: from frame 21 of lap 1, 11 of lap 2
  const ViewScanStatistics r = restricted->scan_statistics(), s = full->scan_statistics();
  EXPECT_EQ(r.templates_scanned, s.templates_scanned);  // the same stores were scanned ...
  EXPECT_LT(r.templates_read * 2, s.templates_read);    // ... reading under half the templates
}

// Localising (recognise()) after mapping lap 1: a frame the sequence does not decide goes to
// the front end's recognise_among() over the windows' templates, so it recognises what the full
// scan recognises wherever that template is a candidate, and reads far fewer templates.
TEST(IndexedFrontEnd, LocalisingRecognisesAmongTheCandidatesOnly) {
  const SystemConfig c = route_config();
  const std::vector<cv::Mat> frames = distinct_two_laps();
  auto restricted = make_cells(c, true);
  auto full = make_cells(c, false);
  for (int f = 0; f < kPlaces; ++f) {
    restricted->process(frames[f], ChannelOrder::kBGR);
    full->process(frames[f], ChannelOrder::kBGR);
  }
  const ViewScanStatistics mapped_r = restricted->scan_statistics();
  const ViewScanStatistics mapped_s = full->scan_statistics();
  int among = 0, recognised = 0, last = -1;
  for (int f = kPlaces; f < 2 * kPlaces; ++f) {
    const ViewMatch a = restricted->recognise(frames[f], ChannelOrder::kBGR);
    const ViewMatch b = full->recognise(frames[f], ChannelOrder::kBGR);
    ASSERT_FALSE(a.sequence) << "frame " << f;
    ASSERT_FALSE(a.is_new) << "frame " << f;
    const std::vector<int>& candidates = restricted->last_front_end_candidates();
    EXPECT_TRUE(full->last_front_end_candidates().empty());
    if (candidates.empty()) {  // not searched yet (the first L frames): the full scan
      ASSERT_EQ(a.id, b.id) << "frame " << f;
      if (a.id >= 0) last = a.id;
      continue;
    }
    ++among;
    EXPECT_TRUE(std::is_sorted(candidates.begin(), candidates.end()));
    EXPECT_GE(candidates.front(), 0);
    // The continuity: the cells within ±index_window of the last one recognised are candidates.
    for (int id = std::max(0, last - c.sequence.index_window);
         last >= 0 && id <= std::min(kPlaces - 1, last + c.sequence.index_window); ++id)
      EXPECT_TRUE(std::binary_search(candidates.begin(), candidates.end(), id))
          << "frame " << f << ", cell " << id;
    EXPECT_LT(candidates.size(), restricted->size() / 4) << "frame " << f;  // 21 of 120 at most
    if (b.id >= 0 && std::binary_search(candidates.begin(), candidates.end(), b.id)) {
      ASSERT_EQ(a.id, b.id) << "frame " << f;
      ASSERT_EQ(a.error, b.error) << "frame " << f;
    } else {
      // Not a candidate: the restricted scan cannot name it, and names no better template.
      ASSERT_TRUE(a.id < 0 || std::binary_search(candidates.begin(), candidates.end(), a.id));
    }
    recognised += a.id == f - kPlaces;
    if (a.id >= 0) last = a.id;
  }
  EXPECT_GE(among, kPlaces - 12);    // every frame from the L-th on
  EXPECT_GE(recognised, among - 1);  // the index finds the place: the revisit is recognised
  EXPECT_EQ(restricted->size(), static_cast<std::size_t>(kPlaces));  // nothing was learned
  const ViewScanStatistics r = restricted->scan_statistics(), s = full->scan_statistics();
  EXPECT_LT((r.templates_read - mapped_r.templates_read) * 3,
            s.templates_read - mapped_s.templates_read);

  // index_localise_scan = every: the full scan again, whatever the candidates.
  SystemConfig every = c;
  every.sequence.index_localise_scan = "every";
  auto scanning = make_cells(every, true);
  for (int f = 0; f < kPlaces; ++f) scanning->process(frames[f], ChannelOrder::kBGR);
  for (int f = kPlaces; f < 2 * kPlaces; ++f) {
    const ViewMatch a = scanning->recognise(frames[f], ChannelOrder::kBGR);
    const ViewMatch b = full->recognise(frames[f], ChannelOrder::kBGR);
    ASSERT_TRUE(scanning->last_front_end_candidates().empty()) << "frame " << f;
    ASSERT_EQ(a.id, b.id) << "frame " << f;
    ASSERT_EQ(a.error, b.error) << "frame " << f;
  }
}

}  // namespace
}  // namespace ratslam::sequence_matching
