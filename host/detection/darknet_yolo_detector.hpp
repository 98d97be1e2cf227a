// YOLOv2 (Redmon & Farhadi 2017, the detector of Deng et al. 2023) through OpenCV's DNN module,
// from a Darknet .cfg + .weights pair and a class-names file (one name per line, as coco.names).
// OpenCV's [region] layer applies the YOLOv2 activations itself: each output row is one anchor
// of one grid cell, [x, y, w, h, objectness, p_1 .. p_C] with x, y, w, h relative to the input
// image and p_c = objectness * softmax(class logits)_c. Here each row's best class becomes a box
// when p_c > confidence_threshold; overlapping boxes of one class are reduced by NMS.
#pragma once

#include <opencv2/dnn.hpp>
#include <string>
#include <vector>

#include "detection/detection.hpp"

namespace ratslam::detection {

struct YoloParams {
  std::string cfg_path;      //!< Darknet network description (.cfg)
  std::string weights_path;  //!< Darknet weights (.weights)
  std::string names_path;    //!< class names, one per line, in the network's class order
  //! A box is kept when its best class score objectness * P(class) exceeds this (darknet's
  //! default detection threshold for YOLOv2 demos is 0.24; 0.25 is the common OpenCV sample value).
  double confidence_threshold = 0.25;
  //! Boxes of one class overlapping by more than this IoU are suppressed (darknet: 0.45).
  double nms_threshold = 0.45;

  //! Throws ParameterError naming the field (empty paths, thresholds outside [0, 1]).
  void validate() const;
};

class DarknetYoloDetector final : public ObjectDetector {
 public:
  //! Loads the network and the names. Throws std::runtime_error naming the file that is missing
  //! or unreadable, or when the names file does not match the network's class count.
  explicit DarknetYoloDetector(const YoloParams& params);
  std::vector<Detection> detect(const cv::Mat& bgr, std::size_t frame_index) override;
  std::string name() const override { return "yolo"; }

  const std::vector<std::string>& class_names() const { return names_; }

  //! The decoding step on its own: region-layer rows (CV_32F, 5 + classes columns) to boxes in
  //! an image of image_size, thresholded and NMS-reduced per class; best score first.
  static std::vector<Detection> decode_region_output(const cv::Mat& rows,
                                                     const std::vector<std::string>& names,
                                                     cv::Size image_size,
                                                     double confidence_threshold,
                                                     double nms_threshold);

 private:
  YoloParams params_;
  cv::dnn::Net net_;
  std::vector<std::string> names_;
  cv::Size input_size_;
};

}  // namespace ratslam::detection
