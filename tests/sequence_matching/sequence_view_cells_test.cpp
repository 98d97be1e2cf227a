// Sequence view cells on a generated route whose single frames are ambiguous (each place looks
// exactly like several others) but whose sequences are not; the state round trip; the decision
// rule's edges.
#include "sequence_matching/sequence_view_cells.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "common/parameter_check.hpp"
#include "eval/sequence_eval_frontend.hpp"
#include "frontends/gsom_view_cells.hpp"
#include "registry/frontend_registry.hpp"
#include "sequence_matching/block_look_frame.hpp"
#include "sequence_matching/sequence_state.hpp"
#include "sequence_matching/vulkan_decisions.hpp"
#include "slam/angle_constants.hpp"
#include "support/expect_error.hpp"
#include "support/running_in_ci.hpp"

namespace ratslam::sequence_matching {
namespace {

constexpr int kPlaces = test::kTwoLapPlaces;

std::vector<int> place_looks() { return test::two_lap_place_looks(); }

// Texture k: 64x32 grey blocks; a lap adds a little noise so laps are not pixel-identical.
cv::Mat frame_of(int texture, int lap, int place) {
  return test::block_look_frame(texture, lap, place);
}

SystemConfig route_config(int length) {
  SystemConfig c;
  c.view.template_x_size = 16;
  c.view.template_y_size = 8;
  c.view.vt_shift_match = 0;
  c.view.vt_step_match = 1;
  c.view.vt_match_threshold = 0.05;
  c.sequence.length = length;
  c.sequence.enhancement_radius = 5;
  c.sequence.uniqueness_radius = 5;
  c.sequence.exclude_recent = 30;
  c.sequence.uniqueness_threshold = 1.05;
  return c;
}

std::shared_ptr<engine::ComputeBackend> cpu() {
  return std::shared_ptr<engine::ComputeBackend>(engine::create_backend(engine::BackendKind::kCpu));
}

std::unique_ptr<SequenceViewCells> make_cells(const SystemConfig& c) {
  auto backend = cpu();
  return std::make_unique<SequenceViewCells>(std::make_unique<TemplateViewCells>(c.view, backend),
                                             make_frame_descriptor_encoder("raw", c), c.sequence,
                                             backend);
}

// Two laps of the route (or of its first `places` places).
std::vector<cv::Mat> two_laps(int places = kPlaces) { return test::two_lap_frames(places); }

TEST(SequenceViewCells, FindsEveryRevisitWherePlainSadCannot) {
  const SystemConfig c = route_config(14);
  const std::vector<cv::Mat> frames = two_laps();
  auto cells = make_cells(c);
  TemplateViewCells plain(c.view, cpu());
  std::vector<int> template_frame;  // plain: template id -> frame that made it
  int sequence_correct = 0, sequence_wrong = 0, plain_correct = 0;
  for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
    const ViewMatch m = cells->process(frames[f], ChannelOrder::kBGR);
    const ViewMatch p = plain.process(frames[f], ChannelOrder::kBGR);
    if (p.is_new) template_frame.push_back(f);
    if (f < kPlaces) {
      // Within the first lap nothing is older than exclude_recent and alike in sequence.
      EXPECT_EQ(m.frame, -1) << "frame " << f;
      continue;
    }
    const int place = f - kPlaces;
    if (m.frame >= 0) (m.frame == place ? sequence_correct : sequence_wrong)++;
    if (!p.is_new && template_frame[p.id] == place) ++plain_correct;
  }
  // Every second-lap frame whose whole sequence lies in the second lap is recognised at its
  // place; none anywhere is recognised at a wrong one.
  EXPECT_GE(sequence_correct, kPlaces - (c.sequence.length - 1));
  EXPECT_EQ(sequence_wrong, 0);
  // A single frame's nearest template is one of ~10 identical looks: mostly the wrong place.
  EXPECT_LT(plain_correct, kPlaces / 3);
}

TEST(SequenceViewCells, RecognisedFramesFeedTheTemplateActiveThere) {
  const SystemConfig c = route_config(14);
  const std::vector<cv::Mat> frames = two_laps();
  auto cells = make_cells(c);
  std::vector<int> active;  // template active at each frame
  int recognised = 0;
  for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
    const ViewMatch m = cells->process(frames[f], ChannelOrder::kBGR);
    const SequenceDecision& d = cells->last_decision();
    EXPECT_EQ(m.frame >= 0, d.recognised) << "frame " << f;
    if (m.frame >= 0) {
      ++recognised;
      EXPECT_FALSE(m.is_new);
      EXPECT_EQ(m.frame, f - kPlaces) << "frame " << f;  // only second-lap frames, at their place
      EXPECT_EQ(m.id, active[m.frame]);
      EXPECT_EQ(d.end, m.frame);
      EXPECT_TRUE(d.has_second);
      EXPECT_GE(d.uniqueness, c.sequence.uniqueness_threshold);
    }
    active.push_back(m.id);
  }
  // Every second-lap frame whose sequence of L frames lies in the second lap is recognised.
  EXPECT_GE(recognised, kPlaces - (c.sequence.length - 1));
  EXPECT_EQ(cells->frames(), frames.size());
}

// Circular column shift of a 64-column frame by `columns` (a panoramic camera turned).
cv::Mat turned(const cv::Mat& image, int columns) {
  cv::Mat out(image.size(), image.type());
  for (int x = 0; x < image.cols; ++x)
    image.col(x).copyTo(out.col(((x + columns) % image.cols + image.cols) % image.cols));
  return out;
}

// A panoramic camera that comes round the second lap turned by a quarter: a frame recognised by
// its sequence carries the rotation of its best shift against the recognised frame, as a
// single-frame panoramic match does (ViewMatch::relative_rad, 2 pi offset / width).
TEST(SequenceViewCells, PanoramicRecognitionCarriesTheRotation) {
  SystemConfig c = route_config(14);
  c.view.vt_panoramic = true;
  constexpr int kPlacesHere = 60;
  const std::vector<int> looks = place_looks();
  std::vector<cv::Mat> frames;
  for (int lap = 0; lap < 2; ++lap)
    for (int p = 0; p < kPlacesHere; ++p) {
      const cv::Mat f = frame_of(looks[p], lap, p);
      frames.push_back(lap == 0 ? f : turned(f, 16));  // 16 of 64 columns: 4 template columns
    }
  auto cells = make_cells(c);
  // The 16-column template sees the turn as 4 of its columns. The stored frame's column
  // (c + o) mod 16 meets the query's column c: the turned query's column c is the stored frame's
  // column c - 4, so o = -4 = 12, a heading of 2 pi 12 / 16 - 2 pi = -pi / 2.
  const double want = -kPi / 2;
  int recognised = 0;
  for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
    const ViewMatch m = cells->process(frames[f], ChannelOrder::kBGR);
    if (m.frame < 0) continue;
    ++recognised;
    EXPECT_EQ(m.frame, f - kPlacesHere) << "frame " << f;
    EXPECT_NEAR(m.relative_rad, want, 1e-12) << "frame " << f;
  }
  EXPECT_GE(recognised, kPlacesHere - (c.sequence.length - 1));

  // Localisation against the first lap recognises the turned frames with the same rotation.
  auto loc = make_cells(c);
  for (int f = 0; f < kPlacesHere; ++f) loc->process(frames[f], ChannelOrder::kBGR);
  int localised = 0;
  for (int f = kPlacesHere; f < 2 * kPlacesHere; ++f) {
    const ViewMatch m = loc->recognise(frames[f], ChannelOrder::kBGR);
    if (m.frame < 0) continue;
    ++localised;
    EXPECT_NEAR(m.relative_rad, want, 1e-12) << "frame " << f;
  }
  EXPECT_GE(localised, kPlacesHere - (c.sequence.length - 1));
}

// On vulkan the columns stay on the device (DistanceColumnStore::push_column, the match error
// from one entry read back, the heading from one stored frame read back): the decisions must be
// the cpu backend's, which takes each column through the host. Straight and panoramic (the second
// lap turned), mapping and then localising a second session.
TEST(SequenceViewCells, VulkanDecidesAsCpuWithTheColumnsOnTheDevice) {
  RATSLAM_SEQUENCE_VULKAN_OR_SKIP(vulkan);
  for (bool panoramic : {false, true}) {
    SCOPED_TRACE(panoramic ? "panoramic" : "straight");
    SystemConfig c = route_config(14);
    c.view.vt_panoramic = panoramic;
    auto cells_on = [&](std::shared_ptr<engine::ComputeBackend> backend) {
      return std::make_unique<SequenceViewCells>(
          std::make_unique<TemplateViewCells>(c.view, backend),
          make_frame_descriptor_encoder("raw", c), c.sequence, backend);
    };
    constexpr int kPlacesHere = 60;
    const std::vector<int> looks = place_looks();
    std::vector<cv::Mat> frames;
    for (int lap = 0; lap < 2; ++lap)
      for (int p = 0; p < kPlacesHere; ++p) {
        const cv::Mat f = frame_of(looks[p], lap, p);
        frames.push_back(lap == 1 && panoramic ? turned(f, 16) : f);
      }
    auto want = cells_on(cpu());
    auto got = cells_on(vulkan);
    int recognised = 0;
    auto expect_same = [&](const ViewMatch& w, const ViewMatch& g, int f) {
      test::expect_decided_alike(want->last_decision(), got->last_decision(), c.sequence.length, f);
      test::expect_matched_alike(w, g, f);
      recognised += g.sequence ? 1 : 0;
    };
    for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
      const ViewMatch w = want->process(frames[f], ChannelOrder::kBGR);
      const ViewMatch g = got->process(frames[f], ChannelOrder::kBGR);
      expect_same(w, g, f);
    }
    EXPECT_GE(recognised, kPlacesHere - (c.sequence.length - 1));
    for (int f = kPlacesHere; f < 2 * kPlacesHere; ++f) {  // the second lap again, localising
      const ViewMatch w = want->recognise(frames[f], ChannelOrder::kBGR);
      const ViewMatch g = got->recognise(frames[f], ChannelOrder::kBGR);
      expect_same(w, g, f);
    }
  }
}

TEST(SequenceViewCells, NoDecisionBeforeLColumns) {
  SystemConfig c = route_config(14);
  c.sequence.exclude_recent = 14;
  c.sequence.enhancement_radius = 0;
  auto cells = make_cells(c);
  const std::vector<cv::Mat> frames = two_laps();
  // Frame t brings its column only when t >= 1, so the L-th column comes with frame L, and an
  // end is searchable once t > exclude_recent.
  for (int f = 0; f <= 14; ++f) {
    cells->process(frames[f], ChannelOrder::kBGR);
    EXPECT_FALSE(cells->last_decision().searched) << "frame " << f;
  }
  cells->process(frames[15], ChannelOrder::kBGR);
  EXPECT_TRUE(cells->last_decision().searched);     // 15 stored frames, 15 - 14 = 1 end
  EXPECT_FALSE(cells->last_decision().has_second);  // and no second one to be unique against
  EXPECT_FALSE(cells->last_decision().recognised);
}

TEST(SequenceViewCells, ResumedStateDecidesExactlyAsAnUninterruptedRun) {
  const SystemConfig c = route_config(14);
  const std::vector<cv::Mat> frames = two_laps();
  auto whole = make_cells(c);
  std::vector<ViewMatch> expected;
  for (const cv::Mat& f : frames) expected.push_back(whole->process(f, ChannelOrder::kBGR));

  auto first = make_cells(c);
  const std::size_t stop = kPlaces + 20;  // in the middle of the recognised second lap
  for (std::size_t f = 0; f < stop; ++f) first->process(frames[f], ChannelOrder::kBGR);
  const ViewCellsState saved = first->state();
  auto resumed = make_cells(c);
  resumed->restore(saved);
  EXPECT_EQ(resumed->frames(), stop);
  for (std::size_t f = stop; f < frames.size(); ++f) {
    const ViewMatch m = resumed->process(frames[f], ChannelOrder::kBGR);
    EXPECT_EQ(m.id, expected[f].id) << "frame " << f;
    EXPECT_EQ(m.is_new, expected[f].is_new) << "frame " << f;
    EXPECT_EQ(m.frame, expected[f].frame) << "frame " << f;
  }
}

// Two laps given as two traversals (e.g. two folders): no sequence spans the boundary, so the
// second lap's first L - 1 frames get no sequence decision (their sequences would reach back
// into the first lap's last frames), and every later one is recognised at its own place.
TEST(SequenceViewCells, NoSequenceSpansATraversalBoundary) {
  const SystemConfig c = route_config(14);
  const std::vector<cv::Mat> frames = two_laps();
  auto cells = make_cells(c);
  int correct = 0, wrong = 0;
  for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
    if (f == kPlaces) cells->begin_traversal();
    const ViewMatch m = cells->process(frames[f], ChannelOrder::kBGR);
    if (f < kPlaces) continue;
    const bool blind = f < kPlaces + c.sequence.length - 1;
    EXPECT_EQ(cells->last_decision().searched, !blind) << "frame " << f;
    if (m.frame >= 0 && m.sequence) (m.frame == f - kPlaces ? correct : wrong)++;
  }
  EXPECT_EQ(correct, kPlaces - (c.sequence.length - 1));
  EXPECT_EQ(wrong, 0);
}

// start_length: the second traversal's frames from its S-th on are searched with the sequence
// they have (c = S .. L - 1 frames) and recognised at their own place, where without it the first
// L - 1 get no sequence; the frames with L columns decide exactly as without it.
TEST(SequenceViewCells, StartLengthMatchesATraversalsFirstFrames) {
  SystemConfig c = route_config(14);
  SystemConfig started = c;
  started.sequence.start_length = 5;
  const std::vector<cv::Mat> frames = two_laps();
  auto plain = make_cells(c);
  auto cells = make_cells(started);
  int correct = 0, wrong = 0, start_correct = 0;
  for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
    if (f == kPlaces) {
      plain->begin_traversal();
      cells->begin_traversal();
    }
    const ViewMatch p = plain->process(frames[f], ChannelOrder::kBGR);
    const ViewMatch m = cells->process(frames[f], ChannelOrder::kBGR);
    const SequenceDecision& d = cells->last_decision();
    if (f < kPlaces) {
      EXPECT_EQ(m.frame, p.frame) << "frame " << f;  // the first traversal has no earlier one
      continue;
    }
    const int into = f - kPlaces;  // frames of the second traversal before this one
    EXPECT_EQ(d.searched, into + 1 >= 5) << "frame " << f;
    if (into + 1 >= c.sequence.length) {
      EXPECT_EQ(m.id, p.id) << "frame " << f;
      EXPECT_EQ(m.frame, p.frame) << "frame " << f;
      EXPECT_EQ(d.uniqueness, plain->last_decision().uniqueness) << "frame " << f;
    }
    // A short sequence's best end is the frame's own place; whether it is unique enough to be
    // recognised grows with its length.
    if (d.searched && into + 1 < c.sequence.length) {
      EXPECT_EQ(d.end, into) << "frame " << f;
    }
    if (m.frame >= 0 && m.sequence) {
      (m.frame == into ? correct : wrong)++;
      if (into + 1 < c.sequence.length && m.frame == into) ++start_correct;
    }
  }
  EXPECT_EQ(wrong, 0);
  // Of the traversal's frames 4 .. 12 (sequences of 5 .. 13 frames), at least the last five
  // (9 .. 13 frames: uniqueness 1.24 .. 1.49 here against the threshold 1.05) are recognised.
  EXPECT_GE(start_correct, 5);
  EXPECT_EQ(correct, kPlaces - (c.sequence.length - 1) + start_correct);
}

// A start frame with c columns decides as view cells of length c do at that frame: the short
// search is the definition's search over the traversal's first c frames.
TEST(SequenceViewCells, StartFramesSearchAsASequenceOfTheirLength) {
  SystemConfig c = route_config(14);
  c.sequence.start_length = 5;
  const std::vector<cv::Mat> frames = two_laps();
  auto cells = make_cells(c);
  std::vector<std::unique_ptr<SequenceViewCells>> shorter;  // L = 5 .. 13, no start_length
  for (int length = 5; length < c.sequence.length; ++length) {
    SystemConfig s = route_config(length);
    s.sequence.exclude_recent = c.sequence.exclude_recent;
    shorter.push_back(make_cells(s));
  }
  for (int f = 0; f < kPlaces + c.sequence.length; ++f) {
    if (f == kPlaces) {
      cells->begin_traversal();
      for (auto& s : shorter) s->begin_traversal();
    }
    cells->process(frames[f], ChannelOrder::kBGR);
    for (auto& s : shorter) s->process(frames[f], ChannelOrder::kBGR);
    const int columns = f - kPlaces + 1;
    if (f < kPlaces || columns < 5 || columns >= c.sequence.length) continue;
    const SequenceDecision& got = cells->last_decision();
    const SequenceDecision& want = shorter[static_cast<std::size_t>(columns - 5)]->last_decision();
    EXPECT_TRUE(got.searched) << "frame " << f;
    EXPECT_EQ(got.end, want.end) << "frame " << f;
    EXPECT_EQ(got.score, want.score) << "frame " << f;
    EXPECT_EQ(got.uniqueness, want.uniqueness) << "frame " << f;
  }
}

// Two laps as two traversals, whole and again saved `stop` frames in and restored: the restored
// view cells decide every later frame as the whole run did (searched or not, view, uniqueness).
void expect_resume_inside_the_second_traversal(const SystemConfig& c, std::size_t stop) {
  const std::vector<cv::Mat> frames = two_laps();
  auto whole = make_cells(c);
  std::vector<ViewMatch> expected;
  std::vector<SequenceDecision> decided;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f == kPlaces) whole->begin_traversal();
    expected.push_back(whole->process(frames[f], ChannelOrder::kBGR));
    decided.push_back(whole->last_decision());
  }
  auto first = make_cells(c);
  for (std::size_t f = 0; f < stop; ++f) {
    if (f == kPlaces) first->begin_traversal();
    first->process(frames[f], ChannelOrder::kBGR);
  }
  auto resumed = make_cells(c);
  resumed->restore(first->state());
  for (std::size_t f = stop; f < frames.size(); ++f) {
    const ViewMatch m = resumed->process(frames[f], ChannelOrder::kBGR);
    EXPECT_EQ(resumed->last_decision().searched, decided[f].searched) << "frame " << f;
    EXPECT_EQ(resumed->last_decision().uniqueness, decided[f].uniqueness) << "frame " << f;
    EXPECT_EQ(m.id, expected[f].id) << "frame " << f;
    EXPECT_EQ(m.frame, expected[f].frame) << "frame " << f;
  }
}

// A state saved inside the blind stretch after a traversal boundary resumes exactly: the
// boundary travels with the state, so the restored search does not reach back across it.
TEST(SequenceViewCells, ResumedStateKeepsTheTraversalBoundary) {
  expect_resume_inside_the_second_traversal(route_config(14), kPlaces + 5);
}

// A state saved inside the start stretch resumes exactly: the short search is made from the
// stored frames, so a restored run decides those frames as the uninterrupted one.
TEST(SequenceViewCells, StartLengthResumesExactly) {
  SystemConfig c = route_config(14);
  c.sequence.start_length = 5;
  expect_resume_inside_the_second_traversal(c, kPlaces + 7);
}

TEST(SequenceEvalFrontEnd, ReplayBeginsTraversalsAsTheOnlineViewCells) {
  SystemConfig c = route_config(14);
  const std::vector<cv::Mat> frames = two_laps();
  auto eval_frontend = eval::make_sequence_eval_frontend("raw", c);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f == kPlaces) eval_frontend->begin_traversal();
    eval_frontend->add_frame(frames[f]);
  }
  auto online = make_cells(c);
  const std::vector<ViewMatch> replayed = eval_frontend->replay(c.sequence.uniqueness_threshold);
  int blind_sequence_matches = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f == kPlaces) online->begin_traversal();
    const ViewMatch m = online->process(frames[f], ChannelOrder::kBGR);
    ASSERT_EQ(replayed[f].id, m.id) << "frame " << f;
    ASSERT_EQ(replayed[f].frame, m.frame) << "frame " << f;
    if (f >= kPlaces && f < kPlaces + 13 && m.sequence) ++blind_sequence_matches;
  }
  EXPECT_EQ(blind_sequence_matches, 0);
}

// The frames of a state are read back from the backend (the descriptors' only copy): they are
// what the encoder made, state_since gives the tail from a frame on, and a version-3 state (every
// frame packed into front_end) or one split between the packed record and `frames` restores to
// the same decisions as the whole state.
TEST(SequenceViewCells, StateFramesAreTheEncodedDescriptorsAndEveryFormRestoresAlike) {
  const SystemConfig c = route_config(14);
  const std::vector<cv::Mat> frames = two_laps();
  auto whole = make_cells(c);
  std::vector<ViewMatch> expected;
  for (const cv::Mat& f : frames) expected.push_back(whole->process(f, ChannelOrder::kBGR));

  auto first = make_cells(c);
  const std::size_t stop = kPlaces + 20;
  for (std::size_t f = 0; f < stop; ++f) first->process(frames[f], ChannelOrder::kBGR);
  const ViewCellsState saved = first->state();
  const auto encoder = make_frame_descriptor_encoder("raw", c);
  const std::size_t bytes = encoder->layout().size();
  ASSERT_EQ(saved.frames.first, 0u);
  ASSERT_EQ(saved.frames.size(), stop);
  ASSERT_EQ(saved.frames.descriptor_bytes, bytes);
  for (std::size_t f = 0; f < stop; f += 17) {
    const FrameDescriptor d = encoder->encode(frames[f], ChannelOrder::kBGR);
    EXPECT_TRUE(
        std::equal(d.bytes.begin(), d.bytes.end(), saved.frames.descriptors.begin() + f * bytes))
        << "frame " << f;
  }
  SequenceFrames packed_none;
  const std::vector<std::uint8_t> own =
      unpack_sequence_state(saved.front_end, encoder->layout(), &packed_none);
  EXPECT_EQ(packed_none.template_of_frame.size(), 0u);  // the frames are not in front_end

  const ViewCellsState tail = first->state_since(saved.records.size(), stop - 10);
  EXPECT_EQ(tail.frames.first, stop - 10);
  ASSERT_EQ(tail.frames.size(), 10u);
  EXPECT_TRUE(std::equal(tail.frames.descriptors.begin(), tail.frames.descriptors.end(),
                         saved.frames.descriptors.begin() + (stop - 10) * bytes));
  EXPECT_TRUE(std::equal(tail.frames.templates.begin(), tail.frames.templates.end(),
                         saved.frames.templates.begin() + (stop - 10)));
  EXPECT_EQ(first->state_since(0, stop).frames.size(), 0u);
  EXPECT_THROW(first->state_since(0, stop + 1), std::invalid_argument);

  // Version 3: all frames packed; split: the first 50 packed, the rest in `frames`.
  auto packed_state = [&](std::size_t packed_frames) {
    ViewCellsState s = saved;
    SequenceFrames f;
    f.bytes.assign(saved.frames.descriptors.begin(),
                   saved.frames.descriptors.begin() + packed_frames * bytes);
    f.template_of_frame.assign(saved.frames.templates.begin(),
                               saved.frames.templates.begin() + packed_frames);
    s.front_end = pack_sequence_state(own, f, encoder->layout());
    s.frames.first = packed_frames;
    s.frames.descriptors.erase(s.frames.descriptors.begin(),
                               s.frames.descriptors.begin() + packed_frames * bytes);
    s.frames.templates.erase(s.frames.templates.begin(),
                             s.frames.templates.begin() + packed_frames);
    return s;
  };
  for (std::size_t packed_frames : {stop, std::size_t{50}, std::size_t{0}}) {
    SCOPED_TRACE(testing::Message() << packed_frames << " frames packed");
    auto resumed = make_cells(c);
    resumed->restore(packed_state(packed_frames));
    EXPECT_EQ(resumed->frames(), stop);
    for (std::size_t f = stop; f < frames.size(); ++f) {
      const ViewMatch m = resumed->process(frames[f], ChannelOrder::kBGR);
      ASSERT_EQ(m.id, expected[f].id) << "frame " << f;
      ASSERT_EQ(m.frame, expected[f].frame) << "frame " << f;
    }
  }
  // Frames that do not follow the packed ones are refused.
  ViewCellsState gap = packed_state(50);
  gap.frames.first = 51;
  EXPECT_ERROR_MENTIONING(std::invalid_argument, make_cells(c)->restore(gap), {"from 51", "50"});
}

// The float-descriptor path (gist: GSOM view cells, L2 columns) through a save and a restore.
TEST(SequenceViewCells, GistFrontEndResumesExactly) {
  const SystemConfig c = route_config(14);
  constexpr int kShortLap = 60;  // Gist costs ~10-30 ms a frame: a shorter route
  std::vector<cv::Mat> frames = two_laps(kShortLap);
  frames.resize(kShortLap + 30);  // into the recognised second lap
  auto make_gist = [&c] {
    auto backend = cpu();
    return std::make_unique<SequenceViewCells>(
        std::make_unique<frontends::GsomViewCells>(frontends::GsomParams{}, backend),
        make_frame_descriptor_encoder("gist", c), c.sequence, backend);
  };
  auto whole = make_gist();
  std::vector<ViewMatch> expected;
  for (const cv::Mat& f : frames) expected.push_back(whole->process(f, ChannelOrder::kBGR));
  int recognised = 0;
  for (const ViewMatch& m : expected) recognised += m.frame >= 0;
  EXPECT_GT(recognised, 0);  // the comparison below covers sequence decisions

  auto first = make_gist();
  const std::size_t stop = kShortLap + 18;
  for (std::size_t f = 0; f < stop; ++f) first->process(frames[f], ChannelOrder::kBGR);
  auto resumed = make_gist();
  resumed->restore(first->state());
  for (std::size_t f = stop; f < frames.size(); ++f) {
    const ViewMatch m = resumed->process(frames[f], ChannelOrder::kBGR);
    ASSERT_EQ(m.id, expected[f].id) << "frame " << f;
    ASSERT_EQ(m.is_new, expected[f].is_new) << "frame " << f;
    ASSERT_EQ(m.frame, expected[f].frame) << "frame " << f;
  }
}

TEST(SequenceViewCells, LocalisesASecondSessionWithoutLearning) {
  const SystemConfig c = route_config(14);
  const std::vector<cv::Mat> frames = two_laps();
  auto cells = make_cells(c);
  for (int f = 0; f < kPlaces; ++f) cells->process(frames[f], ChannelOrder::kBGR);
  const std::size_t templates = cells->size();
  int correct = 0, wrong = 0;
  for (int f = kPlaces; f < 2 * kPlaces; ++f) {
    const ViewMatch m = cells->recognise(frames[f], ChannelOrder::kBGR);
    EXPECT_FALSE(m.is_new);
    if (m.frame >= 0) (m.frame == f - kPlaces ? correct : wrong)++;
  }
  EXPECT_EQ(cells->size(), templates);
  EXPECT_EQ(cells->frames(), static_cast<std::size_t>(kPlaces));
  EXPECT_GE(correct, kPlaces - 13);  // the first L - 1 queries have no sequence yet
  EXPECT_EQ(wrong, 0);
}

// start_length while localising: the session's query frames are stored nowhere, so the short
// search of a session's first frames is made from the session's own queries, and their best ends
// are their places (a search made from the map's newest frames instead would not be).
TEST(SequenceViewCells, StartLengthLocalisesASessionsFirstFrames) {
  SystemConfig c = route_config(14);
  c.sequence.start_length = 5;
  const std::vector<cv::Mat> frames = two_laps();
  auto cells = make_cells(c);
  for (int f = 0; f < kPlaces; ++f) cells->process(frames[f], ChannelOrder::kBGR);
  int start_correct = 0, wrong = 0;
  for (int f = kPlaces; f < 2 * kPlaces; ++f) {
    const ViewMatch m = cells->recognise(frames[f], ChannelOrder::kBGR);
    const int into = f - kPlaces;
    const SequenceDecision& d = cells->last_decision();
    if (into + 1 < c.sequence.length) {
      EXPECT_EQ(d.searched, into + 1 >= 5) << "frame " << f;
      if (d.searched) {
        EXPECT_EQ(d.end, into) << "frame " << f;
      }
      if (m.sequence && m.frame == into) ++start_correct;
    }
    if (m.sequence && m.frame != into) ++wrong;
  }
  EXPECT_GE(start_correct, 5);
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(cells->frames(), static_cast<std::size_t>(kPlaces));
}

TEST(SequenceEvalFrontEnd, ReplayDecidesAsTheOnlineViewCells) {
  SystemConfig c = route_config(14);
  const std::vector<cv::Mat> frames = two_laps();
  auto eval_frontend = eval::make_sequence_eval_frontend("raw", c);
  for (const cv::Mat& f : frames) eval_frontend->add_frame(f);
  SystemConfig held = c;
  held.sequence.single_frame_loops = false;
  auto held_frontend = eval::make_sequence_eval_frontend("raw", held);
  for (const cv::Mat& f : frames) held_frontend->add_frame(f);
  for (double u : {0.0, 0.5, 1.05, 100.0}) {
    c.sequence.uniqueness_threshold = u;
    held.sequence.uniqueness_threshold = u;
    auto held_online = make_cells(held);
    const std::vector<ViewMatch> held_replayed = held_frontend->replay(u);
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const ViewMatch m = held_online->process(frames[f], ChannelOrder::kBGR);
      ASSERT_EQ(held_replayed[f].id, m.id) << "held, u " << u << " frame " << f;
      ASSERT_EQ(held_replayed[f].frame, m.frame) << "held, u " << u << " frame " << f;
    }
    auto online = make_cells(c);
    const std::vector<ViewMatch> replayed = eval_frontend->replay(u);
    ASSERT_EQ(replayed.size(), frames.size());
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const ViewMatch m = online->process(frames[f], ChannelOrder::kBGR);
      ASSERT_EQ(replayed[f].id, m.id) << "u " << u << " frame " << f;
      ASSERT_EQ(replayed[f].is_new, m.is_new) << "u " << u << " frame " << f;
      ASSERT_EQ(replayed[f].frame, m.frame) << "u " << u << " frame " << f;
    }
  }
}

TEST(SequenceViewCells, SingleFrameLoopsCanBeHeldBack) {
  SystemConfig c = route_config(14);
  c.sequence.uniqueness_threshold = 100.0;  // the sequence never decides: the front end alone
  const std::vector<cv::Mat> frames = two_laps();
  auto alone = make_cells(c);
  c.sequence.single_frame_loops = false;
  auto held = make_cells(c);
  std::vector<long long> last_active;  // template id -> last frame of `held`
  int loops_alone = 0, held_back = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const ViewMatch a = alone->process(frames[f], ChannelOrder::kBGR);
    const ViewMatch h = held->process(frames[f], ChannelOrder::kBGR);
    if (!h.is_new && h.frame < 0) {
      // A single-frame match that stands is onto a template active a moment ago.
      ASSERT_LT(static_cast<std::size_t>(h.id), last_active.size());
      EXPECT_LE(static_cast<long long>(f) - last_active[h.id], c.sequence.exclude_recent);
    }
    if (h.frame >= 0) {
      EXPECT_EQ(h.frame, static_cast<long long>(f) - 1);  // held back onto the previous frame
      ++held_back;
    }
    if (!a.is_new && a.frame < 0 && f > 0) ++loops_alone;
    if (static_cast<std::size_t>(h.id) >= last_active.size()) last_active.resize(h.id + 1, -1);
    last_active[h.id] = static_cast<long long>(f);
  }
  // On this route the raw front end closes many loops by single frames (mostly onto twins).
  EXPECT_GT(held_back, 20);
  EXPECT_GT(loops_alone, held_back);
}

// map_uniqueness_threshold: a recognised match below it is still the view cells' recognition
// (last_decision) but not the frame's view: the front end decides, exactly as when the sequence
// decides nothing; a match that reaches it is handed on as without the threshold.
TEST(SequenceViewCells, MapUniquenessThresholdLeavesWeakMatchesToTheFrontEnd) {
  SystemConfig c = route_config(14);
  const std::vector<cv::Mat> frames = two_laps();
  auto every = make_cells(c);  // threshold 0: every recognised match is handed on
  std::vector<double> uniqueness;
  for (const cv::Mat& f : frames) {
    every->process(f, ChannelOrder::kBGR);
    if (every->last_decision().recognised) uniqueness.push_back(every->last_decision().uniqueness);
  }
  ASSERT_GT(uniqueness.size(), 20u);
  std::sort(uniqueness.begin(), uniqueness.end());
  const double middle = uniqueness[uniqueness.size() / 2];  // hands on about half of them
  c.sequence.map_uniqueness_threshold = middle;
  auto gated = make_cells(c);
  SystemConfig never = c;
  never.sequence.map_uniqueness_threshold = 1e9;  // nothing is unique enough to hand on
  auto none = make_cells(never);
  SystemConfig silent = route_config(14);
  silent.sequence.uniqueness_threshold = 1e9;  // the sequence never decides: the front end alone
  auto alone = make_cells(silent);
  every = make_cells(route_config(14));  // again, frame by frame beside the others
  int handed = 0, kept = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    every->process(frames[f], ChannelOrder::kBGR);
    const ViewMatch g = gated->process(frames[f], ChannelOrder::kBGR);
    const ViewMatch n = none->process(frames[f], ChannelOrder::kBGR);
    const ViewMatch a = alone->process(frames[f], ChannelOrder::kBGR);
    // Never handing on is the front end alone, frame by frame, while recognising as before.
    EXPECT_EQ(n.id, a.id) << f;
    EXPECT_EQ(n.is_new, a.is_new) << f;
    EXPECT_FALSE(n.sequence) << f;
    EXPECT_EQ(none->last_decision().recognised, every->last_decision().recognised) << f;
    const SequenceDecision& d = gated->last_decision();
    EXPECT_EQ(d.recognised, every->last_decision().recognised) << f;
    EXPECT_EQ(g.sequence, d.recognised && d.uniqueness >= middle) << f;
    if (g.sequence) {
      EXPECT_EQ(g.frame, d.end) << f;
      ++handed;
    } else if (d.recognised) {
      ++kept;
    }
  }
  EXPECT_GT(handed, 5);
  EXPECT_GT(kept, 5);
  SequenceParams bad;
  bad.map_uniqueness_threshold = -0.5;
  test::expect_error_mentioning<ParameterError>([&] { bad.validate(); },
                                                {"sequence.map_uniqueness_threshold", "-0.5"});
}

// map_uniqueness_threshold_other_traversal: a match of a frame of an earlier traversal is handed
// on at its own threshold, one within the traversal at map_uniqueness_threshold. The route: lap 1
// as one traversal, then a second traversal that drives lap 2 twice, so its second pass can match
// lap 1 (another traversal) or its own first pass (the same one). Eval's replay of what the full
// run hands on decides the same frames.
TEST(SequenceViewCells, MatchesOfAnEarlierTraversalHaveTheirOwnMapThreshold) {
  SystemConfig c = route_config(14);
  c.sequence.map_uniqueness_threshold = 1e9;  // nothing within a traversal is handed on
  c.sequence.map_uniqueness_threshold_other_traversal = 0.0;
  const std::vector<cv::Mat> laps = two_laps();
  std::vector<cv::Mat> frames(laps.begin(), laps.end());
  frames.insert(frames.end(), laps.begin() + kPlaces, laps.end());  // lap 2 again
  auto cells = make_cells(c);
  auto eval_frontend = eval::make_sequence_eval_frontend("raw", c);
  std::vector<ViewMatch> online;
  int across = 0, within = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f == static_cast<std::size_t>(kPlaces)) {
      cells->begin_traversal();
      eval_frontend->begin_traversal();
    }
    eval_frontend->add_frame(frames[f]);
    online.push_back(cells->process(frames[f], ChannelOrder::kBGR));
    const SequenceDecision& d = cells->last_decision();
    if (!d.recognised) {
      EXPECT_FALSE(online.back().sequence) << f;
      continue;
    }
    const bool other = d.end < kPlaces;
    EXPECT_EQ(online.back().sequence, other) << f;
    (other ? across : within)++;
  }
  EXPECT_GT(across, 20);
  EXPECT_GT(within, 5);
  const std::vector<ViewMatch> replayed =
      eval_frontend->replay_handed_over(c.sequence.uniqueness_threshold);
  ASSERT_EQ(replayed.size(), online.size());
  for (std::size_t f = 0; f < online.size(); ++f) {
    EXPECT_EQ(replayed[f].id, online[f].id) << f;
    EXPECT_EQ(replayed[f].is_new, online[f].is_new) << f;
    EXPECT_EQ(replayed[f].frame, online[f].frame) << f;
  }
  // -1 is "as map_uniqueness_threshold": then nothing is handed on at all.
  c.sequence.map_uniqueness_threshold_other_traversal = -1.0;
  auto same = make_cells(c);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f == static_cast<std::size_t>(kPlaces)) same->begin_traversal();
    EXPECT_FALSE(same->process(frames[f], ChannelOrder::kBGR).sequence) << f;
  }
  SequenceParams bad;
  bad.map_uniqueness_threshold_other_traversal = -0.5;
  test::expect_error_mentioning<ParameterError>(
      [&] { bad.validate(); }, {"sequence.map_uniqueness_threshold_other_traversal", "-0.5"});
}

TEST(SequenceParams, ErrorsNameTheKeyAndValue) {
  SequenceParams p;
  p.length = 10;
  p.speed_min = -1;
  test::expect_error_mentioning<ParameterError>([&] { p.validate(); }, {"sequence.speed_min"});
  p = SequenceParams{};
  p.length = 10;
  p.speed_max = 0.5;  // below speed_min: an empty range
  test::expect_error_mentioning<ParameterError>([&] { p.validate(); },
                                                {"sequence.speed_max", "0.5"});
  p = SequenceParams{};
  p.length = 60;  // exclude_recent 50 < L
  test::expect_error_mentioning<ParameterError>([&] { p.validate(); },
                                                {"sequence.exclude_recent", "60"});
  p = SequenceParams{};
  p.length = 10;
  p.start_length = 1;  // a sequence of one frame is the front end's job
  test::expect_error_mentioning<ParameterError>([&] { p.validate(); },
                                                {"sequence.start_length", "1"});
  p.start_length = 40;  // >= L: nothing to do, and valid (one value for every L)
  EXPECT_NO_THROW(p.validate());
  p.start_length = 5;
  p.search = "indexed";  // valid, without effect there (the default preset has start_length 5)
  EXPECT_NO_THROW(p.validate());
  p = SequenceParams{};
  p.speed_min = 0.8;
  p.speed_max = 1.2;
  p.speed_step = 0.1;
  EXPECT_EQ(p.speeds().size(), 5u);  // 0.8 .. 1.2 inclusive, whatever the rounding
}

TEST(SequenceState, RoundTripsAndRefusesDamage) {
  DescriptorLayout layout;
  layout.bytes = true;
  layout.sad_shape.width = 2;
  layout.sad_shape.height = 1;
  SequenceFrames frames;
  frames.bytes = {1, 2, 3, 4, 5, 6};
  frames.template_of_frame = {0, 0, 1};
  const std::vector<std::uint8_t> own = {9, 8};
  const std::vector<std::uint8_t> packed = pack_sequence_state(own, frames, layout);
  SequenceFrames back;
  EXPECT_EQ(unpack_sequence_state(packed, layout, &back), own);
  EXPECT_EQ(back.bytes, frames.bytes);
  EXPECT_EQ(back.template_of_frame, frames.template_of_frame);

  EXPECT_EQ(back.traversal_start, 0u);  // not written when 0, as records before it had none
  frames.traversal_start = 2;
  SequenceFrames with_start;
  unpack_sequence_state(pack_sequence_state(own, frames, layout), layout, &with_start);
  EXPECT_EQ(with_start.traversal_start, 2u);
  frames.traversal_start = 0;

  std::vector<std::uint8_t> cut(packed.begin(), packed.end() - 1);
  test::expect_error_mentioning<std::invalid_argument>(
      [&] { unpack_sequence_state(cut, layout, &back); }, {"truncated"});
  DescriptorLayout other = layout;
  other.sad_shape.width = 3;
  test::expect_error_mentioning<std::invalid_argument>(
      [&] { unpack_sequence_state(packed, other, &back); }, {"2 bytes", "3 bytes"});
}

}  // namespace
}  // namespace ratslam::sequence_matching
