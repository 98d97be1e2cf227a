// PNG plots of a run, drawn with OpenCV: the experience map (the topological-metric map) and
// the view-template plot (template id against frame, new vs re-recognised), the two figures
// RatSLAM papers use to show loop closure. Files are written atomically.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "slam/experience_map.hpp"

namespace ratslam {

//! An object of the semantic map as plotted: its map-frame placement and its label.
struct PlottedObject {
  MapObjectPlacement place;
  std::string label;
};

//! A point of a trajectory drawn over the map, map frame, m.
struct PlottedPoint {
  double x = 0.0, y = 0.0;
};

//! Experiences as dots and links as lines, equal-aspect, axes in metres, counts in the title.
//! Objects (the semantic map), one colour per label with a legend: a square at the centroid when
//! the range is known, a short ray along the line of sight otherwise.
//! `ground_truth` (already in the map frame, e.g. aligned with eval::inverse_alignment), when not
//! empty, is drawn as an orange line under the map with a legend ("ground truth", "experience
//! map"); empty, the image is exactly what it was without the argument.
//! Any number of experiences (0 gives an empty, titled plot). Throws std::runtime_error if the
//! file cannot be written.
void write_experience_map_png(const std::vector<Experience>& experiences,
                              const std::vector<ExperienceLink>& links, const std::string& path,
                              int size_px = 800, const std::vector<PlottedObject>& objects = {},
                              const std::vector<PlottedPoint>& ground_truth = {});

//! Every object of the map, placed from its experience's relaxed pose.
std::vector<PlottedObject> plotted_objects(const ExperienceMap& map);

struct TemplatePoint {
  std::size_t frame;  //!< frame index
  int template_id;    //!< view template active at that frame
  bool is_new;        //!< created at this frame (false: an existing template was matched)
};

//! Template id against frame: new templates and matched ones in different colours, with axes,
//! tick labels and a legend. Throws std::runtime_error if the file cannot be written.
void write_template_plot_png(const std::vector<TemplatePoint>& points, const std::string& path,
                             int width_px = 900, int height_px = 500);

}  // namespace ratslam
