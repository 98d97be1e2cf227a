// Loop-closure ground truth in the forms real datasets ship it, and the rule that decides whether
// one matching decision is a true or a false loop closure.
//
// Two forms:
//  * Traversals (e.g. Gardens Point `ground_truth.csv`, header `index,<traversal>,...`): each row
//    is one place, each column names the image of that place in one traversal. The stream holds
//    several traversals one after another; a frame of a later traversal that matches a template
//    made in an earlier traversal is a loop closure, true when the template's frame lies within
//    +-tolerance places of the query's place.
//  * One sequence (e.g. the RTAB-Map samples): a pair list CSV (`query_image,matching_image`) or
//    an N x N matrix image (pixel (r, c) non-zero: frame r shows the place of earlier frame c).
//    A match of frame q onto a template made at frame r counts when q - r >= min_gap; it is true
//    when (q, r') is a ground-truth pair for some |r - r'| <= tolerance.
//  * Reference lists (VPR datasets: a reference folder, then a query folder): each query frame
//    has a list of true reference frames, from a per-query list CSV
//    (`query_index,query_file,ref_indices`, indices 0-based in each folder's natural name order,
//    ref_indices `;`-separated; VPR-Bench's ground_truth_new.npy converts to it with
//    tools/vprbench_ground_truth.py) or from UTM coordinates in the file names (the common VPR
//    downloaders' `database/` and `queries/` folders, names `@east@north@...`: the references
//    within positive_radius metres). A query matching reference r counts (only references are
//    candidates; a query the list CSV leaves out is not scored); it is true when some listed r'
//    has |r - r'| <= tolerance (default 0).
#pragma once

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ratslam::eval {

//! A malformed or unusable ground-truth file; what() names the file and, where there is one, the
//! line.
class GroundTruthError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! Metres within which a database image is a true place of a query (UTM ground truth).
inline constexpr double kDefaultPositiveRadius = 25.0;

//! Where a frame of the evaluated stream comes from.
struct FrameOrigin {
  std::size_t segment = 0;  //!< which --images folder (traversal), 0-based
  std::string folder;       //!< that folder's name (last path component), e.g. "day_left"
  std::string file;         //!< the image file name, e.g. "Image007.jpg"
};

//! Gardens Point style table: place index and one image path per traversal column.
struct CorrespondenceTable {
  std::vector<std::string> traversals;  //!< column names after `index`
  //! place index -> image path per traversal (same order as `traversals`)
  std::vector<std::pair<long long, std::vector<std::string>>> rows;
};

//! Pairs of image names (query, earlier match) of one sequence.
struct LoopPairList {
  std::vector<std::pair<std::string, std::string>> pairs;
  std::vector<int> lines;  //!< source line of each pair (for error messages)
};

//! One row of a per-query list CSV.
struct ReferenceListEntry {
  std::size_t query_index = 0;          //!< 0-based, in the query folder's natural name order
  std::string query_file;               //!< its file name ("" in the file: not checked)
  std::vector<std::size_t> references;  //!< 0-based reference indices, as listed (>= 1)
  int line = 0;                         //!< source line (for error messages)
};

//! Reads `query_index,query_file,ref_indices` rows (ref_indices `;`-separated). Throws
//! GroundTruthError (file:line) for a wrong header or field count, a bad or negative index, a
//! query index given twice, or an empty reference list.
std::vector<ReferenceListEntry> read_reference_list_csv(const std::string& path);

//! The UTM easting and northing in a VPR downloader's file name (`@east@north@...`). Throws
//! GroundTruthError naming the file when it holds none.
std::pair<double, double> utm_of_file_name(const std::string& file);

//! Reads `index,<name>,<name>...` rows. Throws GroundTruthError (file:line) for a missing or
//! wrong header, a wrong field count, a bad, negative or duplicate index.
CorrespondenceTable read_correspondence_csv(const std::string& path);
//! Reads a two-column CSV with a header (`query_image,matching_image`). Throws GroundTruthError
//! (file:line) for a wrong field count or an empty name.
LoopPairList read_loop_pair_csv(const std::string& path);
//! Reads an N x N 8-bit image; returns the (row, column) frame pairs of non-zero pixels.
//! Throws GroundTruthError if it cannot be read or is not square.
std::vector<std::pair<std::size_t, std::size_t>> read_loop_matrix(const std::string& path,
                                                                  std::size_t* size = nullptr);

//! The per-frame ground truth of one evaluated stream.
class LoopGroundTruth {
 public:
  enum class Kind { kTraversals, kSequence, kReferenceLists };

  //! Traversals: place[f] is frame f's place index (-1: unknown, not scored).
  static LoopGroundTruth traversals(std::vector<std::size_t> segments,
                                    std::vector<long long> places, long long tolerance);
  //! One sequence of `frames` frames with true pairs (query, reference), query > reference.
  static LoopGroundTruth sequence(std::size_t frames,
                                  std::vector<std::pair<std::size_t, std::size_t>> pairs,
                                  std::size_t min_gap, std::size_t tolerance);

  //! Reference lists: segments[f] is 0 for a reference frame, 1 for a query frame (references
  //! first); true_refs[f] the true reference frames of query frame f (stream indices); scored[f]
  //! whether the ground truth speaks of query f at all (a query left out of a list CSV is not
  //! scored, like a frame missing from a correspondence table).
  static LoopGroundTruth reference_lists(std::vector<std::size_t> segments,
                                         std::vector<std::vector<std::size_t>> true_refs,
                                         std::vector<bool> scored, std::size_t tolerance);

  //! Loads `path` (correspondence CSV, pair CSV, per-query list CSV, matrix image, or a folder
  //! with `database/` and `queries/`: UTM in the file names; told apart by kind, extension and
  //! header) and maps it onto the stream. tolerance < 0: 3 for traversals, 0 otherwise. Throws
  //! GroundTruthError when a traversal folder is not a column, an image is not in the stream,
  //! the matrix size differs from the frame count, a list entry names a query or reference the
  //! folders do not have, or `path` is VPR-Bench's .npy (the message says how to convert it).
  static LoopGroundTruth load(const std::string& path, const std::vector<FrameOrigin>& frames,
                              long long tolerance, std::size_t min_gap,
                              double positive_radius = kDefaultPositiveRadius);

  Kind kind() const { return kind_; }
  //! "traversals", "sequence" or "reference_lists" (summary.json's ground_truth kind).
  const char* kind_name() const;
  std::size_t frames() const { return frames_; }
  long long tolerance() const { return tolerance_; }
  std::size_t min_gap() const { return min_gap_; }

  //! Would frame `query` matching a template made at frame `reference` be a loop closure?
  bool counts(std::size_t query, std::size_t reference) const;
  //! Is that loop closure true? (Only meaningful where counts().)
  bool correct(std::size_t query, std::size_t reference) const;
  //! Does frame `query` have a true place among the frames it may close a loop onto?
  bool has_true_place(std::size_t query) const { return positive_.at(query); }
  //! Number of frames with a true place: the denominator of recall.
  std::size_t positives() const;

 private:
  void compute_positives();

  Kind kind_ = Kind::kTraversals;
  std::size_t frames_ = 0;
  long long tolerance_ = 0;
  std::size_t min_gap_ = 0;
  std::vector<std::size_t> segments_;
  std::vector<long long> places_;
  //! sequence, reference lists: sorted true references per query
  std::vector<std::vector<std::size_t>> true_refs_;
  std::vector<bool> scored_;  //!< reference lists: the query is in the ground truth
  std::vector<bool> positive_;
};

}  // namespace ratslam::eval
