// The offline detectors (`--detector offline|hog|cascades|none`) on drawn frames: OpenCV's HOG
// people detector must find a drawn standing figure and the frontal-face cascade a drawn face,
// each where it was drawn, and neither may fire on a blank frame. The figures are plain shapes
// (a dark silhouette: head, shoulders, arms, legs; a light oval with dark eyes, nose and mouth);
// probing sizes and places found that the HOG model fires on the figure at heights of 150-200 px
// at every place tried, and the face cascade on the face at radii of 50-70 px, so the tests use
// sizes inside those ranges. The cascades are Debian's opencv-data (/usr/share/opencv4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "detection/cascade_detector.hpp"
#include "detection/detector_factory.hpp"
#include "detection/detector_set.hpp"
#include "detection/hog_people_detector.hpp"
#include "support/expect_error.hpp"

namespace ratslam::detection {
namespace {

const std::string kFaceCascade =
    std::string(kDebianCascadeDir) + "/haarcascades/haarcascade_frontalface_default.xml";

bool cascades_installed() {
  for (const auto& [file, label] : offline_cascades())
    if (!std::filesystem::is_regular_file(std::filesystem::path(kDebianCascadeDir) / file))
      return false;
  return true;
}

// A standing figure `height` px tall, its head's top at (cx, top), dark grey on the frame.
void draw_person(cv::Mat& image, double cx, double top, double height) {
  const double k = height / 176.0;  // drawn on a 176-unit figure
  auto p = [&](double x, double y) { return cv::Point(cvRound(cx + x * k), cvRound(top + y * k)); };
  auto w = [&](double t) { return std::max(1, cvRound(t * k)); };
  const cv::Scalar dark(40, 40, 40);
  cv::circle(image, p(0, 14), w(13), dark, cv::FILLED);         // head
  cv::rectangle(image, p(-8, 26), p(8, 32), dark, cv::FILLED);  // neck
  const std::vector<cv::Point> torso = {p(-26, 32), p(26, 32), p(20, 96), p(-20, 96)};
  cv::fillConvexPoly(image, torso, dark);
  cv::line(image, p(-24, 36), p(-32, 98), dark, w(10));  // arms
  cv::line(image, p(24, 36), p(32, 98), dark, w(10));
  cv::line(image, p(-10, 94), p(-16, 172), dark, w(14));  // legs
  cv::line(image, p(10, 94), p(16, 172), dark, w(14));
}

// A face: a light oval of half-width `r` (and 1.3 r high) centred at `c`, dark eyes, a nose
// line and a mouth.
void draw_face(cv::Mat& image, cv::Point c, double r) {
  const double k = r / 50.0;
  auto s = [&](double a, double b) { return cv::Size(cvRound(a * k), cvRound(b * k)); };
  auto p = [&](double x, double y) {
    return cv::Point(cvRound(c.x + x * k), cvRound(c.y + y * k));
  };
  const cv::Scalar dark(30, 30, 30);
  cv::ellipse(image, c, s(50, 65), 0, 0, 360, cv::Scalar(170, 190, 220), cv::FILLED);
  cv::ellipse(image, p(-22, -20), s(11, 6), 0, 0, 360, dark, cv::FILLED);
  cv::ellipse(image, p(22, -20), s(11, 6), 0, 0, 360, dark, cv::FILLED);
  cv::line(image, p(0, -12), p(-5, 10), cv::Scalar(120, 140, 170), std::max(1, cvRound(3 * k)));
  cv::ellipse(image, p(0, 32), s(20, 6), 0, 0, 360, cv::Scalar(60, 60, 120), cv::FILLED);
}

cv::Mat grey_frame(int width, int height, int level) {
  return cv::Mat(height, width, CV_8UC3, cv::Scalar(level, level, level));
}

// A frame with no object: a smooth left-to-right ramp (gradients, but no shape).
cv::Mat ramp_frame(int width, int height) {
  cv::Mat m(height, width, CV_8UC3);
  for (int x = 0; x < width; ++x)
    m.col(x).setTo(cv::Scalar::all(40 + 160 * x / std::max(1, width - 1)));
  return m;
}

// The box's centre lies within `tolerance` px of (x, y).
void expect_centre_near(const Detection& d, double x, double y, double tolerance) {
  EXPECT_NEAR(d.x, x, tolerance) << d.label;
  EXPECT_NEAR(d.y, y, tolerance) << d.label;
}

TEST(HogPeopleDetector, FindsADrawnFigureWhereItStands) {
  HogPeopleDetector hog;
  EXPECT_EQ(hog.name(), "hog-people");
  for (const double cx : {130.0, 160.0, 190.0}) {
    for (const double height : {150.0, 176.0, 200.0}) {
      SCOPED_TRACE("figure at x " + std::to_string(cx) + ", " + std::to_string(height) + " px");
      cv::Mat frame = grey_frame(320, 320, 200);
      draw_person(frame, cx, 40, height);
      const std::vector<Detection> found = hog.detect(frame, 0);
      ASSERT_FALSE(found.empty());
      for (const Detection& d : found) {
        EXPECT_EQ(d.label, "person");
        // logistic(margin) with min_score 0.5: a positive SVM margin.
        EXPECT_GE(d.score, 0.5);
        EXPECT_LT(d.score, 1.0);
        // The box is around the figure: centred on it and at least as tall.
        expect_centre_near(d, cx, 40 + height / 2, 0.25 * height);
        EXPECT_GE(d.height, height);
        EXPECT_LT(d.height, 2.0 * height);
      }
    }
  }
}

TEST(HogPeopleDetector, SeesNoOneInABlankFrame) {
  HogPeopleDetector hog;
  EXPECT_TRUE(hog.detect(grey_frame(320, 320, 200), 0).empty());
  EXPECT_TRUE(hog.detect(grey_frame(320, 320, 0), 0).empty());
  EXPECT_TRUE(hog.detect(ramp_frame(320, 240), 0).empty());
  // A frame smaller than the 64x128 window cannot hold a person.
  EXPECT_TRUE(hog.detect(grey_frame(60, 100, 200), 0).empty());
}

TEST(HogPeopleDetector, GivesBoxesInTheFullFrameWhenItDownscales) {
  // 640 px wide with max_width 320: detected at half size, the box scaled back.
  HogPeopleParams params;
  params.max_width = 320;
  HogPeopleDetector hog(params);
  cv::Mat frame = grey_frame(640, 640, 200);
  draw_person(frame, 320, 80, 352);
  const std::vector<Detection> found = hog.detect(frame, 0);
  ASSERT_FALSE(found.empty());
  for (const Detection& d : found) {
    expect_centre_near(d, 320, 80 + 352 / 2.0, 0.25 * 352);
    EXPECT_GE(d.height, 352);
  }
}

TEST(HogPeopleDetector, RejectsBadParametersAndImages) {
  HogPeopleParams odd_stride;
  odd_stride.window_stride = 12;
  EXPECT_ERROR_MENTIONING(std::invalid_argument, HogPeopleDetector{odd_stride},
                          "hog_window_stride");
  HogPeopleParams flat_scale;
  flat_scale.scale = 1.0;
  EXPECT_ERROR_MENTIONING(std::invalid_argument, HogPeopleDetector{flat_scale}, "hog_scale");
  HogPeopleDetector hog;
  EXPECT_THROW(hog.detect(cv::Mat(), 0), std::invalid_argument);
  EXPECT_THROW(hog.detect(cv::Mat(200, 200, CV_32FC1, cv::Scalar(0.5)), 0), std::invalid_argument);
}

TEST(CascadeDetector, FindsADrawnFaceWhereItIs) {
  if (!std::filesystem::is_regular_file(kFaceCascade)) GTEST_SKIP() << "no " << kFaceCascade;
  CascadeParams params;
  params.xml_path = kFaceCascade;
  params.label = "face";
  CascadeDetector cascade(params);
  EXPECT_EQ(cascade.name(), "cascade:face");
  for (const int cx : {120, 160, 200}) {
    for (const double r : {50.0, 60.0, 70.0}) {
      SCOPED_TRACE("face at x " + std::to_string(cx) + ", radius " + std::to_string(r));
      cv::Mat frame = grey_frame(320, 240, 90);
      draw_face(frame, {cx, 120}, r);
      const std::vector<Detection> found = cascade.detect(frame, 3);
      ASSERT_FALSE(found.empty());
      for (const Detection& d : found) {
        EXPECT_EQ(d.label, "face");
        EXPECT_EQ(d.score, 1.0);  // cascades give no confidence
        expect_centre_near(d, cx, 120, 0.5 * r);
      }
    }
  }
  // Grey frames work the same as colour ones.
  cv::Mat colour = grey_frame(320, 240, 90), grey;
  draw_face(colour, {160, 120}, 60);
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cascade.detect(grey, 0).size(), cascade.detect(colour, 0).size());
}

TEST(CascadeDetector, SeesNoFaceInABlankFrame) {
  if (!std::filesystem::is_regular_file(kFaceCascade)) GTEST_SKIP() << "no " << kFaceCascade;
  CascadeParams params;
  params.xml_path = kFaceCascade;
  params.label = "face";
  CascadeDetector cascade(params);
  EXPECT_TRUE(cascade.detect(grey_frame(320, 240, 90), 0).empty());
  EXPECT_TRUE(cascade.detect(ramp_frame(320, 240), 0).empty());
  // The drawn figure has no face the cascade knows.
  cv::Mat figure = grey_frame(320, 320, 200);
  draw_person(figure, 160, 40, 176);
  EXPECT_TRUE(cascade.detect(figure, 0).empty());
}

TEST(CascadeDetector, NamesAMissingOrUnreadableCascade) {
  CascadeParams params;
  params.label = "face";
  EXPECT_ERROR_MENTIONING(std::invalid_argument, CascadeDetector{params}, "cascade_xml");
  params.xml_path = "/nonexistent/face.xml";
  EXPECT_ERROR_MENTIONING(std::runtime_error, CascadeDetector{params},
                          {"/nonexistent/face.xml", "opencv-data"});
  params.xml_path = kFaceCascade;
  params.label = "";
  EXPECT_ERROR_MENTIONING(std::invalid_argument, CascadeDetector{params}, "cascade_label");
}

// Boxes chosen by hand, to see DetectorSet's order.
class FixedDetector final : public ObjectDetector {
 public:
  FixedDetector(std::string label, int count) : label_(std::move(label)), count_(count) {}
  std::vector<Detection> detect(const cv::Mat&, std::size_t frame) override {
    std::vector<Detection> out;
    for (int i = 0; i < count_; ++i)
      out.push_back({label_, double(i), double(frame), 1.0, 1.0, 0.5});
    return out;
  }
  std::string name() const override { return "fixed:" + label_; }

 private:
  std::string label_;
  int count_;
};

TEST(DetectorSet, ConcatenatesItsDetectorsBoxesInOrder) {
  std::vector<std::unique_ptr<ObjectDetector>> parts;
  parts.push_back(std::make_unique<FixedDetector>("a", 2));
  parts.push_back(std::make_unique<FixedDetector>("b", 0));
  parts.push_back(std::make_unique<FixedDetector>("c", 1));
  DetectorSet set(std::move(parts));
  EXPECT_EQ(set.name(), "fixed:a+fixed:b+fixed:c");
  const std::vector<Detection> found = set.detect(grey_frame(8, 8, 0), 7);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].label, "a");
  EXPECT_EQ(found[0].x, 0.0);
  EXPECT_EQ(found[1].label, "a");
  EXPECT_EQ(found[1].x, 1.0);
  EXPECT_EQ(found[2].label, "c");
  for (const Detection& d : found) EXPECT_EQ(d.y, 7.0);  // each got the frame number
}

TEST(DetectorSet, RefusesNoDetectorsOrANullOne) {
  EXPECT_ERROR_MENTIONING(std::invalid_argument,
                          DetectorSet(std::vector<std::unique_ptr<ObjectDetector>>{}),
                          "no detectors");
  std::vector<std::unique_ptr<ObjectDetector>> parts;
  parts.push_back(nullptr);
  EXPECT_ERROR_MENTIONING(std::invalid_argument, DetectorSet{std::move(parts)}, "null detector");
}

TEST(DetectorFactory, TheOfflineSetFindsTheFigureAndTheFaceAndNothingInABlankFrame) {
  if (!cascades_installed()) GTEST_SKIP() << "Debian's opencv-data is not installed";
  DetectorOptions options;  // kind "offline", cascades from /usr/share/opencv4
  const std::unique_ptr<ObjectDetector> offline = make_detector(options);
  EXPECT_EQ(offline->name(),
            "hog-people+cascade:face+cascade:face_profile+cascade:upper_body+cascade:full_body+"
            "cascade:licence_plate");
  // A figure on a light left half, a face on a dark right half (the backgrounds of the tests
  // above).
  cv::Mat frame = grey_frame(640, 320, 200);
  frame.colRange(320, 640).setTo(cv::Scalar::all(90));
  draw_person(frame, 160, 40, 176);
  draw_face(frame, {480, 160}, 60);
  bool person = false, face = false;
  for (const Detection& d : offline->detect(frame, 0)) {
    if (d.label == "person" && std::abs(d.x - 160) < 60) person = true;
    if (d.label == "face" && std::abs(d.x - 480) < 40 && std::abs(d.y - 160) < 40) face = true;
  }
  EXPECT_TRUE(person);
  EXPECT_TRUE(face);
  EXPECT_TRUE(offline->detect(grey_frame(640, 320, 200), 1).empty());
  EXPECT_TRUE(offline->detect(ramp_frame(640, 320), 2).empty());
}

TEST(DetectorFactory, BuildsEachKindByName) {
  EXPECT_EQ(detector_kinds(),
            (std::vector<std::string>{"offline", "hog", "cascades", "yolo", "file", "none"}));
  DetectorOptions options;
  options.kind = "hog";
  EXPECT_EQ(make_detector(options)->name(), "hog-people");
  options.kind = "none";
  const std::unique_ptr<ObjectDetector> none = make_detector(options);
  EXPECT_EQ(none->name(), "none");
  cv::Mat figure = grey_frame(320, 320, 200);
  draw_person(figure, 160, 40, 176);
  EXPECT_TRUE(none->detect(figure, 0).empty());  // sees nothing, even a person
  if (cascades_installed()) {
    options.kind = "cascades";
    EXPECT_EQ(make_detector(options)->name(),
              "cascade:face+cascade:face_profile+cascade:upper_body+cascade:full_body+"
              "cascade:licence_plate");
  }
}

TEST(DetectorFactory, NamesWhatIsMissingOrUnknown) {
  DetectorOptions options;
  options.kind = "sonar";
  EXPECT_ERROR_MENTIONING(
      std::invalid_argument, make_detector(options),
      "unknown detector 'sonar' (valid: offline, hog, cascades, yolo, file, none)");
  options.kind = "file";
  EXPECT_ERROR_MENTIONING(std::invalid_argument, make_detector(options), "--detections");
  options.kind = "cascades";
  options.cascade_dir = "/nonexistent/opencv";
  EXPECT_ERROR_MENTIONING(std::runtime_error, make_detector(options),
                          "/nonexistent/opencv/haarcascades/haarcascade_frontalface_default.xml");
}

}  // namespace
}  // namespace ratslam::detection
