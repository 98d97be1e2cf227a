// `ratslam tune`'s layer on a tiny synthetic calibration set: the search space's product and
// files, the split (no query of the report part ever reaches a choice), the JSON path of the
// batch schedulers (same pick as the local path).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "eval/sequence_eval_frontend.hpp"
#include "eval/threshold_sweep.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"
#include "tune/calibration.hpp"
#include "tune/calibration_sets.hpp"
#include "tune/map_calibration.hpp"
#include "tune/sequence_calibration.hpp"
#include "tune/tune_report.hpp"
#include "tune/tune_spec.hpp"

namespace ratslam::tune {
namespace {

constexpr int kPlaces = 40;

// 64x32 blocks: place p looks like texture p % 9 (single frames are ambiguous, runs are not);
// `noise` seeds the jitter.
cv::Mat place_image(int texture, int noise) {
  std::mt19937 look(50 + texture), jit(noise);
  std::uniform_int_distribution<int> level(30, 220), jitter(-6, 6);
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

int texture_of(int place) {
  static const std::vector<int> t = [] {
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> pick(0, 8);
    std::vector<int> v(kPlaces);
    for (int& x : v) x = pick(rng);
    return v;
  }();
  return t[place];
}

std::string image_name(int i) {
  char name[32];
  std::snprintf(name, sizeof(name), "img%03d.png", i);
  return name;
}

// ref/ and qry/ (query q is place q); `report_look_offset` != 0 gives the report part's queries
// other looks (what must not change any choice).
CalibrationSet make_set(const test::TempDir& dir, const std::string& query_folder,
                        int report_look_offset) {
  std::filesystem::create_directories(dir.path() / "ref");
  std::filesystem::create_directories(dir.path() / query_folder);
  CalibrationSet set;
  std::ofstream truth(dir.str("truth_" + query_folder + ".csv"));
  truth << "index,ref," << query_folder << "\n";
  for (int p = 0; p < kPlaces; ++p) {
    const std::string r = dir.str("ref/" + image_name(p));
    const std::string q = dir.str(query_folder + "/" + image_name(p));
    cv::imwrite(r, place_image(texture_of(p), p));
    const int look = p >= kPlaces / 2 ? texture_of(p) + report_look_offset : texture_of(p);
    cv::imwrite(q, place_image(look, 1000 + p));
    set.reference_images.push_back(r);
    set.query_images.push_back(q);
    truth << p << ",ref/" << image_name(p) << "," << query_folder << "/" << image_name(p) << "\n";
  }
  set.ground_truth = dir.str("truth_" + query_folder + ".csv");
  set.tolerance = 1;
  set.split = 0.5;
  return set;
}

SystemConfig tiny_base() {
  SystemConfig c;
  c.view.template_x_size = 16;
  c.view.template_y_size = 8;
  c.view.vt_shift_match = 0;
  c.view.vt_step_match = 1;
  c.sequence.length = 4;
  c.sequence.enhancement_radius = 3;
  c.sequence.uniqueness_radius = 3;
  c.sequence.exclude_recent = 50;  // online only; batch matching raises it to L anyway
  return c;
}

SearchSpace tiny_space() {
  return parse_search_space_ini(
      "[space]\nsequence.length = 2, 5\nsequence.enhancement_radius = 2, 6\n", "tiny");
}

TEST(SearchSpace, ProductOrderAndFiles) {
  const SearchSpace ini = parse_search_space_ini(
      "# a comment\n[space]\nfrontend = raw, gist\nsequence.length = 5, 10, 20\n", "space.ini");
  const SearchSpace json = parse_search_space_json(
      R"({"frontend": ["raw", "gist"], "sequence.length": [5, 10, 20]})", "space.json");
  ASSERT_EQ(ini.trials(), 6u);
  ASSERT_EQ(json.trials(), 6u);
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_EQ(trial_of(ini, k).settings, trial_of(json, k).settings);
  // The last axis fastest.
  EXPECT_EQ(trial_of(ini, 1).label(), "frontend=raw sequence.length=10");
  EXPECT_EQ(trial_of(ini, 3).label(), "frontend=gist sequence.length=5");
  EXPECT_EQ(trial_of(ini, 5).frontend("raw"), "gist");
  test::expect_error_mentioning<SearchSpaceError>(
      [] { parse_search_space_ini("[grid]\n", "s.ini"); }, {"s.ini:1", "[grid]"});
  test::expect_error_mentioning<SearchSpaceError>(
      [] { parse_search_space_ini("[space]\nlength = 5\n", "s.ini"); }, {"s.ini:2", "length"});
  test::expect_error_mentioning<SearchSpaceError>(
      [] { parse_search_space_json(R"({"sequence.length": 5})", "s.json"); },
      {"s.json", "sequence.length"});
  // A value the INI parser refuses names the trial and the key.
  const SearchSpace bad = parse_search_space_ini("[space]\nsequence.speed_min = 0.8, -1\n", "b");
  test::expect_error_mentioning<SearchSpaceError>(
      [&] { enumerate_trials(bad, tiny_base(), "raw"); }, {"trial 1", "speed_min"});
  // A length above the base's exclude_recent raises it (tune's matching would), unless the
  // trial sets exclude_recent: then a value below L is the trial's error.
  SystemConfig short_recent = tiny_base();
  short_recent.sequence.exclude_recent = 4;
  const SearchSpace longer = parse_search_space_ini("[space]\nsequence.length = 3, 8\n", "l");
  const std::vector<Trial> raised = enumerate_trials(longer, short_recent, "raw");
  EXPECT_EQ(raised[0].config(short_recent).sequence.exclude_recent, 4);
  EXPECT_EQ(raised[1].config(short_recent).sequence.exclude_recent, 8);
  const SearchSpace own =
      parse_search_space_ini("[space]\nsequence.length = 8\nsequence.exclude_recent = 5\n", "o");
  test::expect_error_mentioning<SearchSpaceError>(
      [&] { enumerate_trials(own, short_recent, "raw"); }, {"trial 0", "exclude_recent"});
  const SearchSpace fe = parse_search_space_ini("[space]\nfrontend = raw+semantic\n", "f");
  test::expect_error_mentioning<SearchSpaceError>([&] { enumerate_trials(fe, tiny_base(), "raw"); },
                                                  {"raw+semantic", "sequences"});
}

// Trials `a` and `b` of two sets that differ only in the report part: every choose score is the
// same (checked here); returns whether some report score differs (so the check can fail).
bool same_choose_scores_other_report(const std::vector<TrialResult>& a,
                                     const std::vector<TrialResult>& b) {
  bool report_differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_TRUE(a[k].error.empty()) << a[k].error;
    EXPECT_EQ(a[k].choose.curve.size(), b[k].choose.curve.size()) << k;
    for (std::size_t i = 0; i < std::min(a[k].choose.curve.size(), b[k].choose.curve.size()); ++i) {
      EXPECT_EQ(a[k].choose.curve[i].threshold, b[k].choose.curve[i].threshold);
      EXPECT_EQ(a[k].choose.curve[i].counts.true_matches, b[k].choose.curve[i].counts.true_matches);
      EXPECT_EQ(a[k].choose.curve[i].counts.false_matches,
                b[k].choose.curve[i].counts.false_matches);
    }
    report_differs = report_differs || a[k].report.summary.best_f1 != b[k].report.summary.best_f1;
  }
  return report_differs;
}

// The property the split promises: changing every query of the report part changes no score of
// the choose part, hence no choice; the report scores do change (the test can fail).
TEST(Tune, ReportPartNeverChooses) {
  test::TempDir dir("ratslam_tune");
  const CalibrationSet same = make_set(dir, "qry", 0);
  const CalibrationSet other = make_set(dir, "qrx", 4);
  const SystemConfig base = tiny_base();
  const std::vector<Trial> trials = enumerate_trials(tiny_space(), base, "raw");
  const std::vector<TrialResult> a = run_trials(same, trials, base, "raw");
  const std::vector<TrialResult> b = run_trials(other, trials, base, "raw");
  ASSERT_EQ(a.size(), 4u);
  EXPECT_TRUE(same_choose_scores_other_report(a, b));
  EXPECT_EQ(pick_trial(a), pick_trial(b));
  // The sequences find this route: the pick is good on both parts of the unchanged set.
  const TrialResult& chosen = a[pick_trial(a)];
  EXPECT_GT(chosen.choose.summary.best_f1, 0.8);
  EXPECT_GT(chosen.report_at_chosen_threshold.f1, 0.5);
  EXPECT_EQ(chosen.choose.queries, 20u);
  EXPECT_EQ(chosen.report.queries, 20u);
}

// The batch-scheduler path: the spec through JSON, each trial alone, the results through JSON,
// the pick: the same as the local path, and the chosen INI carries the threshold.
TEST(Tune, TrialsThroughJsonPickAsLocally) {
  test::TempDir dir("ratslam_tune");
  TuneSpec spec;
  spec.sets = {make_set(dir, "qry", 0)};
  spec.base = tiny_base();
  spec.space = tiny_space();
  const std::vector<Trial> trials = enumerate_trials(spec.space, spec.base, "raw");
  const std::vector<TrialResult> local = run_trials(spec.sets.front(), trials, spec.base, "raw");

  const TuneSpec back = spec_from_json(nlohmann::json::parse(spec_json(spec).dump()));
  const std::vector<Trial> back_trials = enumerate_trials(back.space, back.base, "raw");
  std::vector<TrialResult> merged;
  for (const Trial& t : back_trials) {
    const TrialResult r =
        run_trial(back.sets.front(), t, back.base, back.default_frontend, nullptr);
    merged.push_back(trial_result_from_json(nlohmann::json::parse(trial_result_json(r).dump())));
  }
  ASSERT_EQ(merged.size(), local.size());
  for (std::size_t k = 0; k < local.size(); ++k) {
    EXPECT_EQ(merged[k].choose.summary.best_f1, local[k].choose.summary.best_f1);
    EXPECT_EQ(merged[k].report_at_chosen_threshold.f1, local[k].report_at_chosen_threshold.f1);
  }
  EXPECT_EQ(pick_trial(merged), pick_trial(local));
  const TrialResult& c = local[pick_trial(local)];
  const SystemConfig chosen = chosen_config(spec, c);
  EXPECT_EQ(chosen.sequence.uniqueness_threshold, c.choose.summary.threshold_at_best_f1);
  EXPECT_EQ(chosen.sequence.length,
            trial_of(spec.space, c.index).config(spec.base).sequence.length);

  write_tune_outputs(dir.str(), spec, local, pick_trial(local), 1.0);
  for (const std::string& f : tune_output_files())
    EXPECT_TRUE(std::filesystem::exists(dir.path() / f)) << f;
}

TEST(Tune, ATrialThatDoesNotFitFailsAlone) {
  test::TempDir dir("ratslam_tune");
  const CalibrationSet set = make_set(dir, "qry", 0);
  const SearchSpace space = parse_search_space_ini("[space]\nsequence.length = 4, 30\n", "s");
  const std::vector<TrialResult> r =
      run_trials(set, enumerate_trials(space, tiny_base(), "raw"), tiny_base(), "raw");
  EXPECT_TRUE(r[0].error.empty());
  EXPECT_NE(r[1].error.find("longer than the 20 query frames"), std::string::npos) << r[1].error;
  EXPECT_EQ(pick_trial(r), 0u);
}

// One sequence revisiting itself: places 0 .. kPlaces-1 (a look of their own each), then the
// same places again (frames kPlaces .. 2 kPlaces-1, other jitter; `report_look_offset` != 0
// gives the revisit frames of the report part other looks). Ground truth: a pair list, frame
// kPlaces + p shows frame p's place.
CalibrationSet make_sequence_set(const test::TempDir& dir, const std::string& folder,
                                 int report_look_offset) {
  std::filesystem::create_directories(dir.path() / folder);
  CalibrationSet set;
  std::ofstream truth(dir.str("pairs_" + folder + ".csv"));
  truth << "query_image,matching_image\n";
  for (int f = 0; f < 2 * kPlaces; ++f) {
    const int p = f % kPlaces;
    int look = p;
    if (f >= kPlaces + kPlaces / 2) look += 100 * report_look_offset;
    const std::string path = dir.str(folder + "/" + image_name(f));
    cv::imwrite(path, place_image(look, f < kPlaces ? p : 1000 + p));
    set.query_images.push_back(path);
    if (f >= kPlaces) truth << image_name(f) << "," << image_name(p) << "\n";
  }
  truth.close();
  set.ground_truth = dir.str("pairs_" + folder + ".csv");
  set.min_gap = 10;
  set.split = 0.5;
  split_one_sequence(set);
  return set;
}

// The frames no sequence decides go to the raw front end (as in eval); a threshold below the
// jitter keeps it from matching the repeated looks, so what is scored is the sequences'.
SystemConfig sequence_base() {
  SystemConfig c = tiny_base();
  c.view.vt_match_threshold = 0.001;
  c.sequence.exclude_recent = 10;
  return c;
}

// The split is in time, after half of the frames with a true place; changing every report
// frame changes no score of the choose part (each frame reads only earlier ones), and the
// report's scores do change.
TEST(TuneOneSequence, ReportFramesNeverChoose) {
  test::TempDir dir("ratslam_tune_seq");
  const CalibrationSet same = make_sequence_set(dir, "seq", 0);
  const CalibrationSet other = make_sequence_set(dir, "sex", 4);
  EXPECT_TRUE(same.one_sequence());
  // 40 revisit frames (40..79); the 20th is frame 59: frames 0..59 choose.
  EXPECT_EQ(same.choose_queries(), 60u);
  EXPECT_EQ(sequence_ground_truth(same).tolerance(), 0);
  const SystemConfig base = sequence_base();
  const std::vector<Trial> trials = enumerate_trials(tiny_space(), base, "raw");
  const std::vector<TrialResult> a = run_trials(same, trials, base, "raw");
  const std::vector<TrialResult> b = run_trials(other, trials, base, "raw");
  ASSERT_EQ(a.size(), 4u);
  EXPECT_TRUE(same_choose_scores_other_report(a, b));
  for (const TrialResult& r : a)
    for (std::size_t i = 0; i < r.choose.curve.size(); ++i) {
      EXPECT_EQ(r.choose.curve[i].counts.positives, 20u);
      EXPECT_EQ(r.report.curve[i].counts.positives, 20u);
    }
  EXPECT_EQ(pick_trial(a), pick_trial(b));
  // The revisit is found: the pick is good on both parts of the unchanged set.
  const TrialResult& chosen = a[pick_trial(a)];
  EXPECT_GT(chosen.choose.summary.best_f1, 0.8);
  EXPECT_GT(chosen.report_at_chosen_threshold.f1, 0.8);
  EXPECT_EQ(chosen.report.queries, 20u);
  // The report point is the choose part's threshold's.
  EXPECT_EQ(chosen.report_at_chosen_threshold.threshold,
            chosen.choose.summary.threshold_at_best_f1);
}

TEST(TuneOneSequence, SpecThroughJsonAndBadSplits) {
  test::TempDir dir("ratslam_tune_seq");
  TuneSpec spec;
  spec.sets = {make_sequence_set(dir, "seq", 0)};
  spec.sets.front().min_gap = 12;
  spec.base = sequence_base();
  spec.space = tiny_space();
  const TuneSpec back = spec_from_json(nlohmann::json::parse(spec_json(spec).dump()));
  EXPECT_TRUE(back.sets.front().one_sequence());
  EXPECT_EQ(back.sets.front().min_gap, 12u);
  EXPECT_EQ(back.sets.front().choose_queries(), spec.sets.front().choose_queries());
  const Trial t = enumerate_trials(back.space, back.base, "raw").front();
  const TrialResult a = run_trial(spec.sets.front(), t, spec.base, "raw", nullptr);
  const TrialResult b = run_trial(back.sets.front(), t, back.base, "raw", nullptr);
  EXPECT_EQ(a.choose.summary.best_f1, b.choose.summary.best_f1);
  EXPECT_EQ(a.report_at_chosen_threshold.f1, b.report_at_chosen_threshold.f1);
  write_tune_outputs(dir.str(), spec, {a}, 0, 1.0);
  std::ifstream report(dir.str("report.md"));
  const std::string text((std::istreambuf_iterator<char>(report)), {});
  EXPECT_NE(text.find("One sequence of 80 frames"), std::string::npos) << text;

  // A trials file whose split leaves a part empty, a loop gap no frame can have, a sequence
  // longer than the choose part.
  nlohmann::json j = spec_json(spec);
  j["sets"][0]["choose_frames"] = 80;
  test::expect_error_mentioning<SearchSpaceError>([&] { spec_from_json(j); },
                                                  {"trials file", "leaves one part empty"});
  CalibrationSet far = spec.sets.front();
  far.min_gap = 100;
  test::expect_error_mentioning<std::invalid_argument>([&] { split_one_sequence(far); },
                                                       {"0 frame(s) with a true place", "100"});
  const SearchSpace longer = parse_search_space_ini("[space]\nsequence.length = 4, 70\n", "s");
  SystemConfig wide = sequence_base();
  wide.sequence.exclude_recent = 70;
  const std::vector<TrialResult> r =
      run_trials(spec.sets.front(), enumerate_trials(longer, wide, "raw"), wide, "raw");
  EXPECT_TRUE(r[0].error.empty()) << r[0].error;
  EXPECT_NE(r[1].error.find("longer than the 60 frames of the choose part"), std::string::npos)
      << r[1].error;
}

// Several sets: each swept on the common grid as it would be alone, and the trial's counts their
// sum at every threshold; the pick reads the sum; through JSON the sum is rebuilt from the sets.
TEST(TuneSeveralSets, CountsAreTheSetsSummed) {
  test::TempDir dir("ratslam_tune_sets");
  TuneSpec spec;
  spec.sets = {make_set(dir, "qry", 0), make_sequence_set(dir, "seq", 0)};
  spec.base = sequence_base();
  spec.space = tiny_space();
  const std::vector<Trial> trials = enumerate_trials(spec.space, spec.base, "raw");
  const std::vector<TrialResult> pooled = run_trials(spec.sets, trials, spec.base, "raw");
  ASSERT_EQ(pooled.size(), 4u);
  const std::vector<double> grid = eval::parse_thresholds(eval::kDefaultSequenceThresholds);
  for (const TrialResult& r : pooled) {
    ASSERT_TRUE(r.error.empty()) << r.error;
    ASSERT_EQ(r.per_set.size(), 2u);
    const TrialResult pair =
        run_trial(spec.sets[0], trials[r.index], spec.base, "raw", nullptr, &grid);
    EXPECT_EQ(r.per_set[0].choose.summary.best_f1, pair.choose.summary.best_f1);
    ASSERT_EQ(r.choose.curve.size(), grid.size());
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const auto& a = r.per_set[0].choose.curve[i].counts;
      const auto& b = r.per_set[1].choose.curve[i].counts;
      EXPECT_EQ(r.choose.curve[i].counts.true_matches, a.true_matches + b.true_matches);
      EXPECT_EQ(r.choose.curve[i].counts.false_matches, a.false_matches + b.false_matches);
      EXPECT_EQ(r.choose.curve[i].counts.positives, 20u + 20u);
      EXPECT_EQ(r.report.curve[i].counts.positives, 20u + 20u);
    }
    EXPECT_EQ(r.report_at_chosen_threshold.threshold, r.choose.summary.threshold_at_best_f1);
    const TrialResult back =
        trial_result_from_json(nlohmann::json::parse(trial_result_json(r).dump()));
    EXPECT_EQ(back.choose.summary.best_f1, r.choose.summary.best_f1);
    EXPECT_EQ(back.report_at_chosen_threshold.f1, r.report_at_chosen_threshold.f1);
    EXPECT_EQ(back.per_set.size(), 2u);
  }
  // The batch path (spec through JSON, one trial on every set) gives the same.
  const TuneSpec spec_back = spec_from_json(nlohmann::json::parse(spec_json(spec).dump()));
  ASSERT_EQ(spec_back.sets.size(), 2u);
  const TrialResult one = run_trial(spec_back.sets, trials[1], spec_back.base, "raw");
  EXPECT_EQ(one.choose.summary.best_f1, pooled[1].choose.summary.best_f1);
  // A trial that fails on one set fails, naming the set.
  std::vector<TrialResult> parts = pooled[0].per_set;
  parts[1].error = "too long";
  EXPECT_EQ(pool_trial_results(parts).error, "calibration set 2: too long");
  write_tune_outputs(dir.str(), spec, pooled, pick_trial(pooled), 1.0);
  std::ifstream report(dir.str("report.md"));
  const std::string text((std::istreambuf_iterator<char>(report)), {});
  EXPECT_NE(text.find("**Calibration set 2.** One sequence of 80 frames"), std::string::npos)
      << text;
}

// --same-queries: every pair set is scored from the space's longest L - 1 of each part on, so a
// trial of L = 2 is scored on the same queries as one of L = 5 (not on its extra 3); a length
// that leaves a part nothing to score is refused.
TEST(TuneSameQueries, EveryTrialScoredOnTheQueriesTheLongestDecides) {
  test::TempDir dir("ratslam_tune_same");
  std::vector<CalibrationSet> sets = {make_set(dir, "qry", 0), make_sequence_set(dir, "seq", 0)};
  const SystemConfig base = sequence_base();
  const std::vector<Trial> trials = enumerate_trials(tiny_space(), base, "raw");
  const std::vector<TrialResult> all = run_trials(sets.front(), trials, base, "raw");
  score_same_queries(sets, trials, base);
  EXPECT_EQ(sets[0].skip_queries, 4u);  // L = 2, 5
  EXPECT_EQ(sets[1].skip_queries, 0u);  // one sequence: not a pair
  const std::vector<TrialResult> same = run_trials(sets.front(), trials, base, "raw");
  for (std::size_t k = 0; k < trials.size(); ++k) {
    EXPECT_EQ(all[k].choose.queries, 20u);
    EXPECT_EQ(same[k].choose.queries, 16u);
    EXPECT_EQ(same[k].report.queries, 16u);
    EXPECT_EQ(same[k].choose.curve.front().counts.positives, 16u);
  }
  const SearchSpace longer = parse_search_space_ini("[space]\nsequence.length = 21\n", "l");
  SystemConfig wide = base;
  wide.sequence.exclude_recent = 21;
  std::vector<CalibrationSet> again = {make_set(dir, "qry", 0)};
  test::expect_error_mentioning<std::invalid_argument>(
      [&] { score_same_queries(again, enumerate_trials(longer, wide, "raw"), wide); },
      {"--same-queries", "21", "part of 20"});
}

// tune --fixed: a set's fixed settings are what every trial gets on that set alone (as if the
// space had them on that set), the trial keeps its own label, --same-queries counts each set's
// own L, and the spec's JSON keeps them. A setting the space varies, or one that makes a trial
// invalid, is refused naming the set.
TEST(TuneFixed, ASetsFixedSettingsAreItsOwnAlone) {
  test::TempDir dir("ratslam_tune_fixed");
  std::vector<CalibrationSet> sets = {make_set(dir, "qry", 0), make_set(dir, "qry2", 0)};
  sets[1].fixed = parse_fixed_settings("sequence.length=7");
  const SystemConfig base = tiny_base();  // L = 4
  const SearchSpace space =
      parse_search_space_ini("[space]\nsequence.enhancement_radius = 2, 6\n", "radius");
  const std::vector<Trial> trials = enumerate_trials(space, base, "raw");
  check_fixed_settings(sets, trials, base, "raw");
  const std::vector<TrialResult> pooled = run_trials(sets, trials, base, "raw");
  const std::vector<double> grid = eval::parse_thresholds(eval::kDefaultSequenceThresholds);
  CalibrationSet plain = sets[1];
  plain.fixed.clear();
  for (std::size_t k = 0; k < trials.size(); ++k) {
    const TrialResult& r = pooled[k];
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.label, trials[k].label());
    EXPECT_EQ(r.per_set[1].label, trials[k].label());
    Trial with_length = trials[k];
    with_length.settings.emplace_back("sequence.length", "7");
    const TrialResult alone_7 = run_trial(plain, with_length, base, "raw", nullptr, &grid);
    const TrialResult alone_4 = run_trial(plain, trials[k], base, "raw", nullptr, &grid);
    const TrialResult first = run_trial(sets[0], trials[k], base, "raw", nullptr, &grid);
    for (std::size_t i = 0; i < grid.size(); ++i) {
      EXPECT_EQ(r.per_set[1].choose.curve[i].counts.true_matches,
                alone_7.choose.curve[i].counts.true_matches);
      EXPECT_EQ(r.per_set[1].report.curve[i].counts.false_matches,
                alone_7.report.curve[i].counts.false_matches);
      EXPECT_EQ(r.per_set[0].choose.curve[i].counts.true_matches,
                first.choose.curve[i].counts.true_matches);
    }
    // L = 7 decides 3 queries fewer per part than L = 4: the fixed length was applied.
    EXPECT_EQ(alone_7.choose.curve.front().counts.true_matches +
                  alone_7.choose.curve.front().counts.false_matches + 3,
              alone_4.choose.curve.front().counts.true_matches +
                  alone_4.choose.curve.front().counts.false_matches);
  }
  // The set's own front end: its setup's, and the pooled trial names each set's.
  std::vector<CalibrationSet> by_frontend = sets;
  by_frontend[1].fixed = parse_fixed_settings("frontend=gist sequence.length=7");
  EXPECT_EQ(set_up_trial(trials[0], by_frontend[1], base, "raw").result.frontend, "gist");
  EXPECT_EQ(set_up_trial(trials[0], by_frontend[1], base, "raw").config.sequence.length, 7);
  std::vector<TrialResult> parts = pooled[0].per_set;
  parts[1].frontend = "gist";
  EXPECT_EQ(pool_trial_results(parts).frontend, "raw|gist");
  // --same-queries: each set's longest L - 1.
  score_same_queries(sets, trials, base);
  EXPECT_EQ(sets[0].skip_queries, 3u);
  EXPECT_EQ(sets[1].skip_queries, 6u);
  // Through the spec's JSON.
  TuneSpec spec;
  spec.sets = by_frontend;
  spec.base = base;
  spec.space = space;
  const TuneSpec back = spec_from_json(nlohmann::json::parse(spec_json(spec).dump()));
  ASSERT_EQ(back.sets.size(), 2u);
  EXPECT_TRUE(back.sets[0].fixed.empty());
  const std::vector<std::pair<std::string, std::string>> want = {{"frontend", "gist"},
                                                                 {"sequence.length", "7"}};
  EXPECT_EQ(back.sets[1].fixed, want);
  // The chosen INI says which settings each set had.
  spec.sets = sets;
  write_tune_outputs(dir.str(), spec, pooled, pick_trial(pooled), 1.0);
  std::ifstream ini(dir.str("chosen.ini"));
  std::string first_line;
  std::getline(ini, first_line);
  EXPECT_NE(first_line.find("set 1: none; set 2: sequence.length=7"), std::string::npos)
      << first_line;
  // Refusals.
  std::vector<CalibrationSet> clash = sets;
  clash[1].fixed = parse_fixed_settings("sequence.enhancement_radius=3");
  test::expect_error_mentioning<SearchSpaceError>(
      [&] { check_fixed_settings(clash, trials, base, "raw"); },
      {"calibration set 2", "sequence.enhancement_radius", "varies"});
  clash[1].fixed = parse_fixed_settings("sequence.length=-3");
  test::expect_error_mentioning<SearchSpaceError>(
      [&] { check_fixed_settings(clash, trials, base, "raw"); },
      {"calibration set 2, with its fixed settings", "length"});
  clash[1].fixed = parse_fixed_settings("frontend=semantic");
  test::expect_error_mentioning<SearchSpaceError>(
      [&] { check_fixed_settings(clash, trials, base, "raw"); }, {"calibration set 2", "semantic"});
  test::expect_error_mentioning<std::invalid_argument>(
      [] { parse_fixed_settings("frontend=gist length=7"); }, {"'length=7'"});
  test::expect_error_mentioning<std::invalid_argument>(
      [] { parse_fixed_settings("sequence.length=7 sequence.length=8"); },
      {"sequence.length", "twice"});
  test::expect_error_mentioning<std::invalid_argument>([] { parse_fixed_settings("  "); },
                                                       {"empty"});
}

// The pick's tie: every trial at the chosen one's choose best F1 is named (failed ones are not),
// the chosen first; the pick among them holds its best F1 at the most thresholds, then is the
// lowest index.
TEST(TunePick, TiesAreNamed) {
  std::vector<TrialResult> r(5);
  const double f1[] = {0.5, 0.9, 0.7, 0.9, 0.9};
  for (std::size_t i = 0; i < r.size(); ++i) {
    r[i].index = i;
    r[i].choose.summary.best_f1 = f1[i];
  }
  r[4].error = "failed";
  ASSERT_EQ(pick_trial(r), 1u);
  EXPECT_EQ(tied_trials(r, 1), (std::vector<std::size_t>{1, 3}));
  // Among equal best F1s, the one that holds it at more thresholds.
  auto curve = [](std::vector<double> f1s) {
    std::vector<eval::PrPoint> c;
    for (double f : f1s) c.push_back({0.0, 1.0, 0.0, f, {}});
    return c;
  };
  r[1].choose.curve = curve({0.2, 0.9, 0.5});
  r[3].choose.curve = curve({0.9, 0.9, 0.4});
  EXPECT_EQ(best_f1_plateau(r[1]), 1u);
  EXPECT_EQ(best_f1_plateau(r[3]), 2u);
  EXPECT_EQ(pick_trial(r), 3u);
  EXPECT_EQ(tied_trials(r, 3), (std::vector<std::size_t>{3, 1}));
  r[3].choose.summary.best_f1 = 0.89;
  EXPECT_EQ(pick_trial(r), 1u);
  EXPECT_EQ(tied_trials(r, 1), (std::vector<std::size_t>{1}));
}

// The encoding cache's key leaves out what no descriptor reads (pose cells, experience map, its
// solver, visual odometry, the sequence search), so a map-key axis encodes once; the front end's
// own keys still split it.
TEST(TuneEncoding, MapOnlyKeysShareAnEncoding) {
  const SystemConfig a = tiny_base();
  SystemConfig map = a;
  map.pose_cells.exp_anchor = "reseat";
  map.pose_cells.exp_delta_pc_threshold = 0.5;
  map.pose_cells.pc_vt_inject_energy = 0.3;
  map.visual_odometry.camera_fov_deg = 70.0;
  map.sequence.map_uniqueness_threshold = 0.5;
  EXPECT_EQ(encoding_key("raw", a), encoding_key("raw", map));
  SystemConfig view = a;
  view.view.template_x_size = 24;
  EXPECT_NE(encoding_key("raw", a), encoding_key("raw", view));
  EXPECT_NE(encoding_key("raw", a), encoding_key("gist", a));
}

// --objective map: a trial's choose part ranks by its map; the map's own keys do not change the
// view cells, so only the map can choose them.
TEST(TunePick, MapObjectiveRanksTheChooseMapFirst) {
  auto trial = [](std::size_t index, double f1, std::size_t localised, std::size_t wrong) {
    TrialResult r;
    r.index = index;
    r.choose.summary.best_f1 = f1;
    MapCounts m;
    m.frames = 100;
    m.localised = localised;
    m.wrong = wrong;
    m.made_new = 100 - localised - wrong;
    r.choose_map = m;
    r.report_map = m;
    return r;
  };
  TuneObjective map;
  map.map = true;
  map.min_map_precision = 0.95;
  // Precision 0.958 / 0.900 / 0.976 / 0.976: the third and fourth reach 0.95 and localise 80;
  // the view's best F1 breaks their tie.
  std::vector<TrialResult> r = {trial(0, 0.9, 70, 3), trial(1, 0.9, 90, 10), trial(2, 0.7, 80, 2),
                                trial(3, 0.8, 80, 2)};
  EXPECT_EQ(pick_trial(r), 0u);  // the view objective: the highest best F1, then the index
  EXPECT_EQ(pick_trial(r, map), 3u);
  EXPECT_EQ(tied_trials(r, 3, map), (std::vector<std::size_t>{3, 2}));
  // None reaches the precision asked: the highest map precision.
  map.min_map_precision = 0.99;
  EXPECT_EQ(pick_trial(r, map), 3u);
  r[1].choose_map->wrong = 0;
  r[1].choose_map->made_new = 10;
  EXPECT_EQ(pick_trial(r, map), 1u);  // precision 1, the only one at 0.99
  // A trial without map scores cannot be ranked by its map.
  r[2].choose_map.reset();
  test::expect_error_mentioning<SearchSpaceError>([&] { pick_trial(r, map); },
                                                  {"--objective map", "trial 2"});
  map.min_map_precision = 1.5;
  EXPECT_THROW(map.validate(), std::invalid_argument);
}

// --pick worst-set: the trial whose largest shortfall from any set's best is the smallest, not
// the best of the pooled counts (where the set with the most frames weighs most).
TEST(TunePick, WorstSetMinimisesTheLargestShortfall) {
  // Two sets' choose best F1 per trial: set 1 is the large one (the pooled F1 follows it).
  const double f1[][2] = {{0.95, 0.40}, {0.90, 0.85}, {0.80, 0.88}, {0.90, 0.85}};
  const double pooled[] = {0.90, 0.89, 0.81, 0.88};
  std::vector<TrialResult> r(4);
  for (std::size_t i = 0; i < r.size(); ++i) {
    r[i].index = i;
    r[i].choose.summary.best_f1 = pooled[i];
    r[i].per_set.resize(2);
    for (std::size_t k = 0; k < 2; ++k) r[i].per_set[k].choose.summary.best_f1 = f1[i][k];
  }
  TuneObjective worst;
  worst.worst_set = true;
  EXPECT_EQ(pick_trial(r), 0u);  // pooled: set 1 decides
  // Set bests 0.95 and 0.88: shortfalls 0.48, 0.05, 0.15, 0.05; trials 1 and 3 tie, the pooled
  // F1 breaks it.
  const std::vector<double> s = worst_set_shortfalls(r);
  EXPECT_NEAR(s[0], 0.48, 1e-12);
  EXPECT_NEAR(s[1], 0.05, 1e-12);
  EXPECT_NEAR(s[2], 0.15, 1e-12);
  EXPECT_EQ(pick_trial(r, worst), 1u);
  EXPECT_EQ(tied_trials(r, 1, worst), (std::vector<std::size_t>{1, 3}));
  // A failed trial neither competes nor sets a set's best.
  r[1].error = "failed";
  r[3].per_set[1].choose.summary.best_f1 = 0.80;
  EXPECT_TRUE(std::isnan(worst_set_shortfalls(r)[1]));
  EXPECT_NEAR(worst_set_shortfalls(r)[3], 0.08, 1e-12);  // 0.95 - 0.90, 0.88 - 0.80
  EXPECT_EQ(pick_trial(r, worst), 3u);
  TuneObjective both = worst;
  both.map = true;
  EXPECT_THROW(both.validate(), std::invalid_argument);
}

// One sequence revisiting itself: one full run, its choose frames scored apart from its report
// frames (as many with a true place as the view's parts); changing every report frame changes
// no choose map; the counts go through JSON; the map key exp_anchor (which the view cells never
// read) moves the map and so the map objective's pick.
TEST(TuneMap, TheChooseMapReadsNoReportFrame) {
  test::TempDir dir("ratslam_tune_map");
  const CalibrationSet same = make_sequence_set(dir, "seq", 0);
  const CalibrationSet other = make_sequence_set(dir, "sex", 4);
  const SystemConfig base = sequence_base();
  const SearchSpace space = parse_search_space_ini(
      "[space]\nratslam.exp_anchor = template, reseat\nratslam.exp_anchor_uniqueness = 0\n", "m");
  const std::vector<Trial> trials = enumerate_trials(space, base, "raw");
  TuneObjective map;
  map.map = true;
  const std::vector<TrialResult> a =
      run_trials(std::vector<CalibrationSet>{same}, trials, base, "raw", map);
  const std::vector<TrialResult> b =
      run_trials(std::vector<CalibrationSet>{other}, trials, base, "raw", map);
  ASSERT_EQ(a.size(), 2u);
  bool report_differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_TRUE(a[k].error.empty()) << a[k].error;
    ASSERT_TRUE(a[k].choose_map && a[k].report_map && b[k].choose_map);
    EXPECT_EQ(a[k].choose_map->frames, 20u);
    EXPECT_EQ(a[k].report_map->frames, 20u);
    EXPECT_EQ(a[k].choose_map->localised, b[k].choose_map->localised);
    EXPECT_EQ(a[k].choose_map->wrong, b[k].choose_map->wrong);
    report_differs = report_differs || a[k].report_map->localised != b[k].report_map->localised;
    const TrialResult back =
        trial_result_from_json(nlohmann::json::parse(trial_result_json(a[k]).dump()));
    ASSERT_TRUE(back.choose_map && back.report_map);
    EXPECT_EQ(back.choose_map->localised, a[k].choose_map->localised);
    EXPECT_EQ(back.report_map->made_new, a[k].report_map->made_new);
  }
  EXPECT_TRUE(report_differs);
  // The view cells are the same in both trials (a tie the view objective breaks by index) ...
  EXPECT_EQ(a[0].choose.summary.best_f1, a[1].choose.summary.best_f1);
  EXPECT_EQ(pick_trial(a), 0u);
  // ... the maps are not: a sequence match re-seats the packet on the matched experience.
  EXPECT_GT(a[1].choose_map->localised, a[0].choose_map->localised);
  EXPECT_EQ(pick_trial(a, map), 1u);
  // The spec's objective goes through JSON.
  TuneSpec spec;
  spec.sets = {same};
  spec.base = base;
  spec.space = space;
  spec.objective = map;
  spec.objective.min_map_precision = 0.9;
  const TuneSpec back = spec_from_json(nlohmann::json::parse(spec_json(spec).dump()));
  EXPECT_TRUE(back.objective.map);
  EXPECT_EQ(back.objective.min_map_precision, 0.9);
  write_tune_outputs(dir.str(), spec, a, pick_trial(a, map), 1.0);
  std::ifstream report(dir.str("report.md"));
  const std::string text((std::istreambuf_iterator<char>(report)), {});
  EXPECT_NE(text.find("by its map (--objective map)"), std::string::npos) << text;
  EXPECT_NE(text.find("| choose map | report map |"), std::string::npos) << text;
}

// Pairs: each part a traversal after the references; its frames with a true place are the
// part's queries (tolerance 1, every query has a place).
TEST(TuneMap, PairPartsAreScoredApart) {
  test::TempDir dir("ratslam_tune_map_pair");
  std::vector<CalibrationSet> sets = {make_set(dir, "qry", 0)};
  SystemConfig base = tiny_base();
  base.pose_cells.exp_anchor = "reseat";  // a sequence match names the matched experience
  base.sequence.exclude_recent = 4;       // the online run searches the stream's last 40 + q
  const std::vector<Trial> trials =
      enumerate_trials(parse_search_space_ini("[space]\nsequence.length = 4\n", "p"), base, "raw");
  TuneObjective map;
  map.map = true;
  const TrialResult r = run_trial(sets, trials[0], base, "raw", map);
  ASSERT_TRUE(r.error.empty()) << r.error;
  ASSERT_TRUE(r.choose_map && r.report_map);
  EXPECT_EQ(r.choose_map->frames, 20u);
  EXPECT_EQ(r.report_map->frames, 20u);
  EXPECT_EQ(r.choose_map->localised + r.choose_map->wrong + r.choose_map->made_new, 20u);
  EXPECT_GT(r.choose_map->localised, 10u);
  // --same-queries scores the map from the same query on as the view.
  score_same_queries(sets, trials, base);
  const TrialResult same = run_trial(sets, trials[0], base, "raw", map);
  EXPECT_EQ(same.choose_map->frames, 17u);
  EXPECT_EQ(same.report_map->frames, 17u);
}

}  // namespace
}  // namespace ratslam::tune
