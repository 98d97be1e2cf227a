// Scoring a batch match against ground truth with eval's machinery: the reference traversal is
// traversal 0 of a two-traversal stream and the queries traversal 1, so LoopGroundTruth reads the
// same ground-truth files as `ratslam eval` (Nordland and Gardens Point `index,<folder>,...`
// tables) and query q matching reference j is true when their places lie within ±tolerance.
//
// At a uniqueness threshold t, a query's match is declared by SequenceMatch::declared(t) (a
// second candidate and uniqueness >= t, sequence_uniqueness.hpp); declared matches
// are true or false (precision), and recall is over the queries that have a true place among the
// references (including the first L-1 queries, which never get a decision).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "eval/ground_truth.hpp"
#include "eval/loop_closure_metrics.hpp"
#include "sequence_matching/batch_sequence_matcher.hpp"

namespace ratslam::sequence_matching {

//! The ground truth of `path` over the reference images then the query images (full paths; the
//! folder name must be a column of a correspondence table), or a per-query list CSV or UTM
//! folder (eval/ground_truth.hpp). tolerance < 0: eval's default (3 for a table, else 0).
//! Throws eval::GroundTruthError naming the file and the problem.
eval::LoopGroundTruth load_batch_ground_truth(
    const std::string& path, const std::vector<std::string>& reference_images,
    const std::vector<std::string>& query_images, long long tolerance,
    double positive_radius = eval::kDefaultPositiveRadius);

//! Is query q's match onto reference j true? (q, j as indices of their own traversals.)
bool batch_match_correct(const eval::LoopGroundTruth& truth, std::size_t references,
                         std::size_t query, std::size_t reference);

//! The counts at threshold t. matches: one per query; truth: from load_batch_ground_truth with
//! `references` reference frames. view_cells holds the reference count (the templates stored).
eval::MatchCounts score_batch_matches(const std::vector<SequenceMatch>& matches,
                                      const eval::LoopGroundTruth& truth, std::size_t references,
                                      double threshold);

//! The thresholds that give every distinct outcome: each distinct uniqueness of a decided query
//! with a second candidate (ascending), thinned to at most max_points evenly ranked values.
//! Empty when no query has one (then no threshold declares a match).
std::vector<double> exact_uniqueness_thresholds(const std::vector<SequenceMatch>& matches,
                                                std::size_t max_points = 1000);

//! One precision-recall point per threshold.
std::vector<eval::PrPoint> sweep_uniqueness(const std::vector<SequenceMatch>& matches,
                                            const eval::LoopGroundTruth& truth,
                                            std::size_t references,
                                            const std::vector<double>& thresholds);

}  // namespace ratslam::sequence_matching
