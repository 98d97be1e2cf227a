// The difference matrix of a batch match as a heat map (difference_matrix.png): queries down,
// references across, the declared matches drawn on it as dots. Large matrices are block-averaged
// onto at most max_side x max_side cells as the tiles stream in, so the full matrix is never held.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ratslam::sequence_matching {

class BatchDifferenceImage {
 public:
  //! queries x references matrix shown on at most max_side cells per axis (max_side >= 1).
  BatchDifferenceImage(std::size_t queries, std::size_t references, std::size_t max_side = 1024);

  //! Adds `count` rows from query `first` (references() values each, row-major); the
  //! BatchSequenceMatcher's DifferenceRowsSink.
  void add_rows(std::size_t first, const float* rows, std::size_t count);

  std::size_t rows() const { return rows_; }  //!< cells down (queries)
  std::size_t cols() const { return cols_; }  //!< cells across (references)
  //! Mean distance of cell (r, c) over the matrix values that fell into it (0 when none did).
  double cell(std::size_t r, std::size_t c) const;
  std::size_t query_cell(std::size_t query) const { return query * rows_ / queries_; }
  std::size_t reference_cell(std::size_t reference) const {
    return reference * cols_ / references_;
  }

  //! A dot drawn on the map: query, reference and whether it is a true match (ground truth),
  //! a false one, or unscored.
  struct Dot {
    std::size_t query = 0;
    std::size_t reference = 0;
    enum class Kind { kUnscored, kTrue, kFalse } kind = Kind::kUnscored;
  };
  //! Writes the heat map (dark = similar) with the dots, a title and axis names, atomically.
  //! Throws std::runtime_error if it cannot be encoded or written.
  void write_png(const std::vector<Dot>& dots, const std::string& title,
                 const std::string& path) const;

 private:
  std::size_t queries_, references_, rows_, cols_;
  std::vector<double> sums_;
  std::vector<std::size_t> counts_;
};

}  // namespace ratslam::sequence_matching
