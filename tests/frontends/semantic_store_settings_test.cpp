// The semantic front end's map-store settings: written and read back exactly, and a malformed
// text is an error naming the key.
#include "frontends/semantic_store_settings.hpp"

#include <gtest/gtest.h>

#include <string>

#include "support/expect_error.hpp"

namespace ratslam::frontends {
namespace {

SemanticStoreSettings unusual() {
  SemanticStoreSettings s;
  s.params.alpha = 0.1 + 0.2;  // not a short decimal: needs all 17 digits
  s.params.beta = 0.05;
  s.params.coarse_threshold = 2.5;
  s.params.recent_templates_excluded = 7;
  s.params.min_label_count = 11;
  s.params.placement.horizontal_fov_deg = 73.5;
  s.params.placement.depth_scale_m = 1.0 / 5000.0;
  s.params.placement.min_depth_m = 0.2;
  s.params.placement.max_depth_m = 12.0;
  s.params.placement.cluster_tolerance_m = 0.4;
  s.detector = "yolo";
  s.yolo_confidence = 0.3;
  s.yolo_nms = 0.5;
  s.depth_images = true;
  return s;
}

TEST(SemanticStoreSettings, ReadBackExactly) {
  const SemanticStoreSettings s = unusual();
  const std::string text = format_semantic_store_settings(s);
  EXPECT_NE(text.find("semantic_alpha = 0.30000000000000004\n"), std::string::npos) << text;
  EXPECT_NE(text.find("detector = yolo\n"), std::string::npos) << text;
  const SemanticStoreSettings r = parse_semantic_store_settings(text);
  EXPECT_EQ(r.params.alpha, s.params.alpha);
  EXPECT_EQ(r.params.beta, s.params.beta);
  EXPECT_EQ(r.params.coarse_threshold, s.params.coarse_threshold);
  EXPECT_EQ(r.params.recent_templates_excluded, s.params.recent_templates_excluded);
  EXPECT_EQ(r.params.min_label_count, s.params.min_label_count);
  EXPECT_EQ(r.params.placement.horizontal_fov_deg, s.params.placement.horizontal_fov_deg);
  EXPECT_EQ(r.params.placement.depth_scale_m, s.params.placement.depth_scale_m);
  EXPECT_EQ(r.params.placement.min_depth_m, s.params.placement.min_depth_m);
  EXPECT_EQ(r.params.placement.max_depth_m, s.params.placement.max_depth_m);
  EXPECT_EQ(r.params.placement.cluster_tolerance_m, s.params.placement.cluster_tolerance_m);
  EXPECT_EQ(r.detector, s.detector);
  EXPECT_EQ(r.yolo_confidence, s.yolo_confidence);
  EXPECT_EQ(r.yolo_nms, s.yolo_nms);
  EXPECT_EQ(r.depth_images, s.depth_images);
  EXPECT_EQ(format_semantic_store_settings(r), text);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(SemanticStoreSettings, MalformedTextNamesTheKey) {
  const std::string text = format_semantic_store_settings(unusual());
  EXPECT_ERROR_MENTIONING(std::invalid_argument,
                          parse_semantic_store_settings(replaced(text, "yolo_nms = 0.5\n", "")),
                          {"lack", "yolo_nms"});
  EXPECT_ERROR_MENTIONING(std::invalid_argument,
                          parse_semantic_store_settings(text + "colour = red\n"),
                          {"unknown key", "colour"});
  EXPECT_ERROR_MENTIONING(std::invalid_argument,
                          parse_semantic_store_settings(
                              replaced(text, "semantic_beta = 0.05", "semantic_beta = 0.05x")),
                          {"semantic_beta", "0.05x", "not a finite number"});
  EXPECT_ERROR_MENTIONING(
      std::invalid_argument,
      parse_semantic_store_settings(
          replaced(text, "semantic_min_label_count = 11", "semantic_min_label_count = 1.5")),
      {"semantic_min_label_count", "not an integer"});
  EXPECT_ERROR_MENTIONING(
      std::invalid_argument,
      parse_semantic_store_settings(replaced(text, "depth_images = yes", "depth_images = maybe")),
      {"depth_images", "yes or no"});
  // Read, then validated as SemanticParams is.
  EXPECT_ERROR_MENTIONING(
      std::invalid_argument,
      parse_semantic_store_settings(
          replaced(text, "semantic_coarse_threshold = 2.5", "semantic_coarse_threshold = 9")),
      "semantic_coarse_threshold");
  EXPECT_ERROR_MENTIONING(std::invalid_argument, parse_semantic_store_settings("just words\n"),
                          "not 'key = value'");
}

}  // namespace
}  // namespace ratslam::frontends
