// ViewTemplateMatcher: the store of view templates and the SAD search of one query against
// all of them (normal mode: +-vt_shift_match columns; panoramic: circular shifts).
// The compute issue moves the scan behind the engine backends; this is the host reference.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "slam/view_template_encoder.hpp"
#include "slam/view_template_params.hpp"

namespace ratslam {

//! Best match of a query over all stored templates.
struct TemplateMatch {
  int template_id = -1;  //!< -1 when no template was compared (empty store / all prefiltered)
  int offset = 0;        //!< best column offset o (normal: shift o - S; panoramic: o)
  double error = std::numeric_limits<double>::infinity();  //!< mean |diff| per compared pixel
  double relative_rad = 0.0;  //!< panoramic: 2*pi*o/X wrapped to (-pi, pi]; else 0
};

class ViewTemplateMatcher {
 public:
  explicit ViewTemplateMatcher(const ViewTemplateParams& params);

  //! Finds the best template for `query` (size X*Y). Templates whose mean differs from the
  //! query's by more than vt_match_threshold + 0.005 are skipped. Ties go to the lowest id, then
  //! the lowest offset. Exact: early exit only abandons offsets that cannot win.
  TemplateMatch match(const ViewTemplate& query) const;

  //! Stores a template; returns its id (= previous size()).
  int add(ViewTemplate templ);

  std::size_t size() const { return templates_.size(); }
  const ViewTemplate& at(int id) const { return templates_.at(static_cast<std::size_t>(id)); }

 private:
  ViewTemplateParams params_;
  std::vector<ViewTemplate> templates_;
};

}  // namespace ratslam
