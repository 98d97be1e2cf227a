// Placing a detected object relative to the camera, for the semantic experience map (Deng et al.
// 2023, section 3.4). With a depth image (RGB-D), from the 3-D points inside the box: the points
// are back-projected with a pinhole camera (focal length from the horizontal field of view,
// principal point at the image centre), the object is the cluster of points within
// cluster_tolerance_m of the median depth (a one-cluster stand-in for the paper's Euclidean
// region growing, which separates the object from the background seen around it), and its
// centroid gives range and bearing, its horizontal spread the extent. Without depth (or with no
// valid depth in the box), only the bearing of the box centre is known.
#pragma once

#include <opencv2/core.hpp>

#include "detection/detection.hpp"
#include "slam/experience_map.hpp"

namespace ratslam::frontends {

struct ObjectPlacementParams {
  double horizontal_fov_deg = 60.0;  //!< camera horizontal field of view, degrees (0, 180)
  //! Metres per depth unit of a 16-bit depth image (0.001: millimetres, Kinect / RTAB-Map;
  //! TUM RGB-D uses 1/5000). 32-bit float depth images are taken as metres.
  double depth_scale_m = 0.001;
  double min_depth_m = 0.1;          //!< nearer depth values are invalid
  double max_depth_m = 20.0;         //!< farther depth values are invalid
  double cluster_tolerance_m = 0.3;  //!< points this close to the median depth are the object

  void validate() const;  //!< throws ParameterError naming the field
};

//! A MapObject (experience_id unset) with only the bearing of the box centre: left of the optical
//! axis is positive, atan((cx - x) / f) with f = (width/2) / tan(fov/2).
MapObject place_from_bearing(const detection::Detection& box, cv::Size image_size,
                             const ObjectPlacementParams& params);

//! A MapObject from the depth points inside the box (depth: CV_16U or CV_32F, any resolution
//! aligned with the colour image of image_size; the box is scaled to it). Falls back to
//! place_from_bearing when the box holds no valid depth.
MapObject place_from_depth(const detection::Detection& box, cv::Size image_size,
                           const cv::Mat& depth, const ObjectPlacementParams& params);

}  // namespace ratslam::frontends
