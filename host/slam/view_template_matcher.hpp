// ViewTemplateMatcher: the store of view templates and the SAD search of one query against all
// of them (normal mode: +-vt_shift_match columns; panoramic: circular shifts). The scan runs in
// the compute backend (engine/): templates are quantised to 8 bits (round(p*255)) and stay
// resident there; the host keeps one copy of the bytes for export.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "slam/view_match.hpp"
#include "slam/view_template_encoder.hpp"
#include "slam/view_template_params.hpp"

namespace ratslam {

//! The engine's SAD shape for these template parameters (panoramic: every shift).
engine::SadShape sad_shape_of(const ViewTemplateParams& params);
//! OpenRatSLAM's SAD query: the mean prefilter at vt_match_threshold + 0.005.
engine::SadQuery sad_query_of(const ViewTemplateParams& params);

//! Best match of a query over all stored templates.
struct TemplateMatch {
  int template_id = -1;  //!< -1 when no template was compared (empty store / all prefiltered)
  int offset = 0;        //!< best column offset o (normal: shift o - S; panoramic: o)
  double error = std::numeric_limits<double>::infinity();  //!< mean |diff| per compared pixel,
                                                           //!< in [0,1] (8-bit SAD / 255)
  double relative_rad = 0.0;  //!< panoramic: 2*pi*o/X wrapped to (-pi, pi]; else 0
};

class ViewTemplateMatcher {
 public:
  //! params are validated (ParameterError). backend: where templates live and the scan runs;
  //! null creates a cpu backend of its own.
  explicit ViewTemplateMatcher(const ViewTemplateParams& params,
                               std::shared_ptr<engine::ComputeBackend> backend = nullptr);

  //! Finds the best template for `query` (X*Y values in [0,1]). Templates whose mean differs from
  //! the query's by more than vt_match_threshold + 0.005 are skipped (compared on 8-bit sums).
  //! Ties go to the lowest id, then the lowest offset. Exact on every backend. Throws
  //! std::invalid_argument if the query has the wrong size.
  TemplateMatch match(const ViewTemplate& query) const;

  //! As match(), against the templates `ids` only (strictly ascending, each < size(); else
  //! std::invalid_argument): the same SAD, prefilter and tie rule, so the result is match()'s
  //! whenever match()'s best template is among them. The scan statistics count size() templates
  //! scanned and only the listed ones read.
  TemplateMatch match_among(const ViewTemplate& query, const std::vector<int>& ids) const;

  //! Stores a template; returns its id (= previous size()).
  int add(const ViewTemplate& templ);
  //! Stores a template given as its 8-bit pixels (X*Y bytes, as pixels() returns them): the map
  //! store's restore. Returns its id. Throws std::invalid_argument for the wrong size.
  int add_pixels(const std::vector<std::uint8_t>& bytes);
  //! Removes every template (and the scan statistics).
  void clear();

  std::size_t size() const { return store_->size(); }
  //! Template `id` as stored: values k/255. Throws std::out_of_range.
  ViewTemplate at(int id) const;
  //! The 8-bit pixels of template `id` (X*Y bytes, row-major), read from the backend's store
  //! (the only copy). Throws std::out_of_range.
  std::vector<std::uint8_t> pixels(int id) const;
  //! Templates first .. first + count - 1 into out (count * X*Y bytes), one read of the store.
  //! Throws std::out_of_range beyond size().
  void read_pixels(std::size_t first, std::size_t count, std::uint8_t* out) const;

  //! round(p*255) of each value, clamped to [0,255].
  static std::vector<std::uint8_t> quantise(const std::vector<double>& values);

  const engine::ComputeBackend& backend() const { return *backend_; }

  //! Scan statistics since construction (all match() calls).
  const ViewScanStatistics& scan_statistics() const { return statistics_; }

 private:
  void check_size(const ViewTemplate& templ, const char* what) const;
  //! The store's answer as a TemplateMatch (error per compared pixel, panoramic heading).
  TemplateMatch to_template_match(const engine::SadMatch& found) const;

  ViewTemplateParams params_;
  std::shared_ptr<engine::ComputeBackend> backend_;
  std::unique_ptr<engine::SadTemplateStore> store_;
  engine::SadQuery query_options_;
  mutable ViewScanStatistics statistics_;
  mutable std::vector<std::uint32_t> ids_;  // match_among's list as the store takes it
};

}  // namespace ratslam
