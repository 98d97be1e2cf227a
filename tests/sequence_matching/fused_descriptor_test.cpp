// Fused sequence descriptors (--frontend raw+gist): the column is the (weighted) mean of the
// parts' z-scored columns; the fused front end's registry entry; the state round trip of mixed
// bytes and floats.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "common/parameter_check.hpp"
#include "registry/frontend_registry.hpp"
#include "sequence_matching/distance_column_store.hpp"
#include "sequence_matching/sequence_state.hpp"
#include "sequence_matching/sequence_view_cells.hpp"
#include "support/expect_error.hpp"

namespace ratslam::sequence_matching {
namespace {

std::shared_ptr<engine::ComputeBackend> cpu() {
  return std::shared_ptr<engine::ComputeBackend>(engine::create_backend(engine::BackendKind::kCpu));
}

SystemConfig small_config(int length) {
  SystemConfig c;
  c.view.template_x_size = 16;
  c.view.template_y_size = 8;
  c.view.vt_shift_match = 0;
  c.view.vt_step_match = 1;
  c.sequence.length = length;
  c.sequence.enhancement_radius = 3;
  c.sequence.uniqueness_radius = 3;
  c.sequence.exclude_recent = 20;
  c.sequence.uniqueness_threshold = 0.5;
  return c;
}

// 64x32 random blocks; `seed` picks the look, `noise` a little jitter on top.
cv::Mat blocks(int seed, int noise) {
  std::mt19937 look(seed), jit(noise);
  std::uniform_int_distribution<int> level(30, 220), jitter(-4, 4);
  cv::Mat image(32, 64, CV_8UC1);
  for (int by = 0; by < 4; ++by)
    for (int bx = 0; bx < 8; ++bx) {
      const int v = level(look);
      for (int y = by * 8; y < by * 8 + 8; ++y)
        for (int x = bx * 8; x < bx * 8 + 8; ++x)
          image.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(v + jitter(jit));
    }
  return image;
}

TEST(ZScoreColumn, HandComputedAndFlat) {
  std::vector<float> c = {1.0f, 2.0f, 3.0f};  // mean 2, population sd sqrt(2/3)
  z_score_column(c.data(), c.size());
  const float z = static_cast<float>(1.0 / std::sqrt(2.0 / 3.0));
  EXPECT_NEAR(c[0], -z, 1e-6);
  EXPECT_NEAR(c[1], 0.0f, 1e-6);
  EXPECT_NEAR(c[2], z, 1e-6);
  std::vector<float> flat = {0.4f, 0.4f, 0.4f};
  z_score_column(flat.data(), flat.size());
  EXPECT_EQ(flat, (std::vector<float>{0.0f, 0.0f, 0.0f}));
  std::vector<float> one = {7.0f};
  z_score_column(one.data(), 1);
  EXPECT_EQ(one[0], 0.0f);
}

TEST(FusedDescriptor, ColumnIsTheMeanOfThePartsZScores) {
  const SystemConfig c = small_config(3);
  const auto fused = make_frame_descriptor_encoder("raw+gist", c);
  const auto raw = make_frame_descriptor_encoder("raw", c);
  const auto gist = make_frame_descriptor_encoder("gist", c);
  ASSERT_TRUE(fused->layout().fused());
  EXPECT_EQ(fused->layout().byte_size(), raw->layout().size());
  EXPECT_EQ(fused->layout().value_size(), gist->layout().size());

  DistanceColumnStore fused_store(fused->layout(), cpu());
  DistanceColumnStore raw_store(raw->layout(), cpu());
  DistanceColumnStore gist_store(gist->layout(), cpu());
  constexpr int kFrames = 6;
  for (int f = 0; f < kFrames; ++f) {
    const cv::Mat image = blocks(f, f);
    const FrameDescriptor d = fused->encode(image, ChannelOrder::kBGR);
    EXPECT_EQ(d.bytes, raw->encode(image, ChannelOrder::kBGR).bytes);
    EXPECT_EQ(d.values, gist->encode(image, ChannelOrder::kBGR).values);
    fused_store.append(d);
    raw_store.append(raw->encode(image, ChannelOrder::kBGR));
    gist_store.append(gist->encode(image, ChannelOrder::kBGR));
  }
  const cv::Mat query = blocks(2, 99);  // place 2 again, other noise
  std::vector<float> got(kFrames), r(kFrames), g(kFrames);
  fused_store.column(fused->encode(query, ChannelOrder::kBGR), got.data());
  raw_store.column(raw->encode(query, ChannelOrder::kBGR), r.data());
  gist_store.column(gist->encode(query, ChannelOrder::kBGR), g.data());
  z_score_column(r.data(), kFrames);
  z_score_column(g.data(), kFrames);
  for (int i = 0; i < kFrames; ++i) EXPECT_NEAR(got[i], 0.5f * (r[i] + g[i]), 1e-5) << i;
  // Both parts agree on the place, so the fused column does too, well below every other.
  for (int i = 0; i < kFrames; ++i) {
    if (i != 2) {
      EXPECT_LT(got[2] + 0.5f, got[i]) << i;
    }
  }

  // The batch form (what `ratslam match` packs) gives the same column.
  const FrameDescriptor q = fused->encode(query, ChannelOrder::kBGR);
  std::vector<float> batch(kFrames);
  fused_store.columns(q.bytes.data(), q.values.data(), 1, batch.data());
  EXPECT_EQ(batch, got);
}

// [sequence] fusion_weights: the column is the weighted mean of the parts' z-scores, the
// weights found by part name (a part not named weighs 1, a name that is no part is unused).
TEST(FusedDescriptor, FusionWeightsGiveTheWeightedMean) {
  SystemConfig c = small_config(3);
  c.sequence.fusion_weights = "gist:3,hsi:7";  // raw not named: 1; hsi is no part here
  ASSERT_NO_THROW(c.validate());
  const auto fused = make_frame_descriptor_encoder("raw+gist", c);
  EXPECT_EQ(fused->layout().part_weights, (std::vector<double>{1.0, 3.0}));
  const auto raw = make_frame_descriptor_encoder("raw", c);
  const auto gist = make_frame_descriptor_encoder("gist", c);
  DistanceColumnStore fused_store(fused->layout(), cpu());
  DistanceColumnStore raw_store(raw->layout(), cpu());
  DistanceColumnStore gist_store(gist->layout(), cpu());
  constexpr int kFrames = 5;
  for (int f = 0; f < kFrames; ++f) {
    const cv::Mat image = blocks(f + 10, f);
    fused_store.append(fused->encode(image, ChannelOrder::kBGR));
    raw_store.append(raw->encode(image, ChannelOrder::kBGR));
    gist_store.append(gist->encode(image, ChannelOrder::kBGR));
  }
  const cv::Mat query = blocks(13, 50);
  std::vector<float> got(kFrames), r(kFrames), g(kFrames);
  fused_store.column(fused->encode(query, ChannelOrder::kBGR), got.data());
  raw_store.column(raw->encode(query, ChannelOrder::kBGR), r.data());
  gist_store.column(gist->encode(query, ChannelOrder::kBGR), g.data());
  z_score_column(r.data(), kFrames);
  z_score_column(g.data(), kFrames);
  for (int i = 0; i < kFrames; ++i) EXPECT_NEAR(got[i], (r[i] + 3.0f * g[i]) / 4.0f, 1e-5) << i;

  // A part weighed 0 drops out: the column is the other part's z-scores alone.
  c.sequence.fusion_weights = "raw:0";
  const auto gist_only = make_frame_descriptor_encoder("raw+gist", c);
  DistanceColumnStore gist_only_store(gist_only->layout(), cpu());
  for (int f = 0; f < kFrames; ++f)
    gist_only_store.append(gist_only->encode(blocks(f + 10, f), ChannelOrder::kBGR));
  gist_only_store.column(gist_only->encode(query, ChannelOrder::kBGR), got.data());
  for (int i = 0; i < kFrames; ++i) EXPECT_NEAR(got[i], g[i], 1e-5) << i;
}

TEST(FusedDescriptor, FusionWeightsErrorsNameTheEntry) {
  SystemConfig c = small_config(3);
  for (const char* bad :
       {"raw", "raw:", ":2", "raw:-1", "raw:nan", "raw:2x", "raw:1,raw:2", "raw:1,,gist:1"}) {
    c.sequence.fusion_weights = bad;
    test::expect_error_mentioning<ParameterError>([&] { c.validate(); },
                                                  {"sequence.fusion_weights"});
  }
  c.sequence.fusion_weights = "raw:0,gist:0";  // valid syntax, but nothing left of raw+gist
  ASSERT_NO_THROW(c.validate());
  test::expect_error_mentioning<ParameterError>(
      [&] { make_frame_descriptor_encoder("raw+gist", c); }, {"sequence.fusion_weights", "0"});
  // Not fused: the weights are not used.
  EXPECT_FALSE(make_frame_descriptor_encoder("gist", c)->layout().fused());
}

TEST(FusedDescriptor, RegistryNamesAndErrors) {
  const FrontEndEntry* e = find_front_end("raw+gist");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->fused_parts, (std::vector<std::string>{"raw", "gist"}));
  EXPECT_EQ(e->view_cell_kind, "templates");  // the first part's view cells
  EXPECT_EQ(find_front_end("raw+gist"), e);   // made once
  EXPECT_NE(find_front_end("gist+hsi+raw"), nullptr);
  EXPECT_EQ(find_front_end("raw+raw"), nullptr);
  EXPECT_EQ(find_front_end("raw+semantic"), nullptr);  // no sequence descriptor
  EXPECT_EQ(find_front_end("raw+"), nullptr);
  EXPECT_EQ(find_front_end("raw+nope"), nullptr);
  test::expect_error_mentioning<std::invalid_argument>(
      [] { make_frame_descriptor_encoder("raw+nope", small_config(3)); }, {"raw+nope", "'+'"});
  test::expect_error_mentioning<std::invalid_argument>(
      [] { eval::make_eval_frontend("raw+gist", small_config(0)); }, {"raw+gist", "--sequence"});
  SystemConfig off = small_config(0);
  const FrontEndOptions none;
  test::expect_error_mentioning<std::invalid_argument>(
      [&] {
        make_front_end_view_cells(*e, {off, [] { return cpu(); }, none});
      },
      {"raw+gist", "--sequence"});
}

// Mixed bytes and floats through a save and a restore: the resumed cells decide exactly as the
// uninterrupted ones (the restored columns are normalised over the frames they had online).
TEST(FusedDescriptor, SequenceViewCellsResumeExactly) {
  SystemConfig c = small_config(5);
  c.sequence.exclude_recent = 15;
  constexpr int kPlaces = 20;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> look(0, 5);  // 6 looks for 20 places: twins everywhere
  std::vector<int> looks(kPlaces);
  for (int& l : looks) l = look(rng);
  std::vector<cv::Mat> frames;
  for (int lap = 0; lap < 2; ++lap)
    for (int p = 0; p < kPlaces; ++p) frames.push_back(blocks(looks[p], 1000 * lap + p));
  const FrontEndEntry& entry = *find_front_end("raw+gist");
  const FrontEndOptions none;
  auto make = [&] {
    auto backend = cpu();
    return make_front_end_view_cells(entry, {c, [backend] { return backend; }, none});
  };
  // One run, its state saved at `stop` (Gist costs ~20 ms a frame: no second run to `stop`).
  auto whole = make();
  const std::size_t stop = kPlaces + 8;
  std::vector<ViewMatch> expected;
  ViewCellsState saved;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f == stop) saved = whole->state();
    expected.push_back(whole->process(frames[f], ChannelOrder::kBGR));
  }
  int correct = 0;
  for (int f = kPlaces; f < 2 * kPlaces; ++f) correct += expected[f].frame == f - kPlaces;
  EXPECT_GE(correct, kPlaces - c.sequence.length);  // revisits found despite the twins

  auto resumed = make();
  resumed->restore(saved);
  for (std::size_t f = stop; f < frames.size(); ++f) {
    const ViewMatch m = resumed->process(frames[f], ChannelOrder::kBGR);
    ASSERT_EQ(m.id, expected[f].id) << "frame " << f;
    ASSERT_EQ(m.frame, expected[f].frame) << "frame " << f;
  }
}

TEST(FusedDescriptor, StateRefusesAnotherKind) {
  DescriptorLayout bytes;
  bytes.sad_shape.width = 2;
  bytes.sad_shape.height = 1;
  DescriptorLayout floats;
  floats.bytes = false;
  floats.dimension = 1;
  DescriptorLayout fused;
  fused.parts = {bytes, floats};
  SequenceFrames frames;
  frames.bytes = {1, 2, 3, 4};
  frames.values = {0.5f, 0.25f};
  frames.template_of_frame = {0, 1};
  const std::vector<std::uint8_t> packed = pack_sequence_state({7}, frames, fused);
  SequenceFrames back;
  EXPECT_EQ(unpack_sequence_state(packed, fused, &back), (std::vector<std::uint8_t>{7}));
  EXPECT_EQ(back.bytes, frames.bytes);
  EXPECT_EQ(back.values, frames.values);
  EXPECT_EQ(back.template_of_frame, frames.template_of_frame);
  test::expect_error_mentioning<std::invalid_argument>(
      [&] { unpack_sequence_state(packed, bytes, &back); }, {"fused"});
  std::vector<std::uint8_t> cut(packed.begin(), packed.end() - 5);
  test::expect_error_mentioning<std::invalid_argument>(
      [&] { unpack_sequence_state(cut, fused, &back); }, {"truncated"});
}

}  // namespace
}  // namespace ratslam::sequence_matching
