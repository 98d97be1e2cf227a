#include "io/plots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "io/atomic_file.hpp"

namespace ratslam {
namespace {

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(230, 230, 230);
const cv::Scalar kLinkColour(200, 150, 90);    // light steel blue (BGR)
const cv::Scalar kExpColour(40, 40, 190);      // dark red
const cv::Scalar kStartColour(40, 160, 40);    // green
const cv::Scalar kNewColour(200, 100, 20);     // blue
const cv::Scalar kMatchedColour(30, 90, 230);  // orange-red
const cv::Scalar kTruthColour(0, 160, 255);    // orange: apart from the map's blue and red
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Margins around the plot area, px: room for the title, tick labels and axis names.
constexpr int kLeft = 72, kRight = 24, kTop = 58, kBottom = 56;

enum class Align { kLeft, kCentre, kRight };

void text(cv::Mat& img, const std::string& s, cv::Point at, Align align, double scale = 0.45,
          int thickness = 1) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(s, kFont, scale, thickness, &baseline);
  if (align == Align::kCentre) at.x -= size.width / 2;
  if (align == Align::kRight) at.x -= size.width;
  cv::putText(img, s, at, kFont, scale, kBlack, thickness, cv::LINE_AA);
}

// Tick positions at a 1-2-5 step, about `target` of them over [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target, double min_step,
                               double* step_out) {
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  step = std::max(step, min_step);
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  *step_out = step;
  return ticks;
}

std::string format_tick(double v, double step) {
  std::ostringstream out;
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << v;
  return out.str();
}

// A linear map from data to pixels over the plot area, with axes, ticks and grid.
struct Axes {
  cv::Rect area;
  double x0, x1, y0, y1;  // data range shown
  double min_step = 0.0;  // 1 for integer axes (frames, ids): no fractional ticks

  cv::Point2d to_px(double x, double y) const {
    return {area.x + (x - x0) / (x1 - x0) * area.width,
            area.y + area.height - (y - y0) / (y1 - y0) * area.height};
  }

  // Sub-pixel drawing (shift 4) keeps dense lines and dots from snapping to a grid.
  static cv::Point fixed(cv::Point2d p) {
    return {static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16))};
  }

  void draw(cv::Mat& img, const std::string& x_name, const std::string& y_name) const {
    double step = 1;
    const int nx = std::max(2, area.width / 90), ny = std::max(2, area.height / 60);
    for (double t : nice_ticks(x0, x1, nx, min_step, &step)) {
      const int px = static_cast<int>(std::lround(to_px(t, y0).x));
      cv::line(img, {px, area.y}, {px, area.y + area.height}, kGrid, 1);
      cv::line(img, {px, area.y + area.height}, {px, area.y + area.height + 5}, kBlack, 1);
      text(img, format_tick(t, step), {px, area.y + area.height + 20}, Align::kCentre);
    }
    for (double t : nice_ticks(y0, y1, ny, min_step, &step)) {
      const int py = static_cast<int>(std::lround(to_px(x0, t).y));
      cv::line(img, {area.x, py}, {area.x + area.width, py}, kGrid, 1);
      cv::line(img, {area.x - 5, py}, {area.x, py}, kBlack, 1);
      text(img, format_tick(t, step), {area.x - 8, py + 5}, Align::kRight);
    }
    cv::rectangle(img, area, kBlack, 1);
    text(img, x_name, {area.x + area.width / 2, area.y + area.height + 42}, Align::kCentre, 0.5);
    // Vertical axis name: drawn upright above the axis, since putText cannot rotate.
    text(img, y_name, {8, area.y - 12}, Align::kLeft, 0.5);
  }
};

void save_png(const cv::Mat& img, const std::string& path) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes)) throw std::runtime_error("cannot encode '" + path + "'");
  write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

void check_size(int w, int h, const char* what) {
  if (w < kLeft + kRight + 50 || h < kTop + kBottom + 50)
    throw std::invalid_argument(std::string(what) + ": image size too small");
}

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

}  // namespace

// long: one picture drawn layer by layer (axes, ground truth, links, experiences, objects,
// legends), every layer through the same metre-to-pixel mapping.
void write_experience_map_png(const std::vector<Experience>& experiences,
                              const std::vector<ExperienceLink>& links, const std::string& path,
                              int size_px, const std::vector<PlottedObject>& objects,
                              const std::vector<PlottedPoint>& ground_truth) {
  check_size(size_px, size_px, "experience map plot");
  cv::Mat img(size_px, size_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect area(kLeft, kTop, size_px - kLeft - kRight, size_px - kTop - kBottom);

  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  double ymin = xmin, ymax = -xmin;
  for (const Experience& e : experiences) {
    xmin = std::min(xmin, e.x), xmax = std::max(xmax, e.x);
    ymin = std::min(ymin, e.y), ymax = std::max(ymax, e.y);
  }
  for (const PlottedObject& o : objects)
    if (o.place.has_range) {
      xmin = std::min(xmin, o.place.x), xmax = std::max(xmax, o.place.x);
      ymin = std::min(ymin, o.place.y), ymax = std::max(ymax, o.place.y);
    }
  for (const PlottedPoint& p : ground_truth) {
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  }
  if (experiences.empty() && xmin > xmax) xmin = ymin = 0, xmax = ymax = 0;
  // A 1 m floor on the extent keeps 0/1 experiences (or a straight line) drawable.
  const double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
  const double span_x = std::max(1.0, xmax - xmin) * 1.08,
               span_y = std::max(1.0, ymax - ymin) * 1.08;
  // Equal aspect: one metre is the same number of pixels along both axes.
  const double px_per_m = std::min(area.width / span_x, area.height / span_y);
  const double half_w = 0.5 * area.width / px_per_m, half_h = 0.5 * area.height / px_per_m;
  const Axes axes{area, cx - half_w, cx + half_w, cy - half_h, cy + half_h};
  axes.draw(img, "x (m)", "y (m)");

  std::unordered_map<int, std::size_t> index_of;
  for (std::size_t i = 0; i < experiences.size(); ++i) index_of[experiences[i].id] = i;
  cv::Mat plot = img(area);  // clip lines and dots to the plot area
  const cv::Point2d offset(area.x, area.y);
  // Under the map, so that where the two agree the map stays visible.
  for (std::size_t i = 1; i < ground_truth.size(); ++i)
    cv::line(plot, Axes::fixed(axes.to_px(ground_truth[i - 1].x, ground_truth[i - 1].y) - offset),
             Axes::fixed(axes.to_px(ground_truth[i].x, ground_truth[i].y) - offset), kTruthColour,
             2, cv::LINE_AA, 4);
  for (const ExperienceLink& link : links) {
    const auto a = index_of.find(link.from), b = index_of.find(link.to);
    if (a == index_of.end() || b == index_of.end()) continue;
    const Experience& ea = experiences[a->second];
    const Experience& eb = experiences[b->second];
    cv::line(plot, Axes::fixed(axes.to_px(ea.x, ea.y) - offset),
             Axes::fixed(axes.to_px(eb.x, eb.y) - offset), kLinkColour, 1, cv::LINE_AA, 4);
  }
  const int radius = size_px >= 600 ? 3 : 2;
  for (const Experience& e : experiences)
    cv::circle(plot, Axes::fixed(axes.to_px(e.x, e.y) - offset), radius * 16, kExpColour,
               cv::FILLED, cv::LINE_AA, 4);
  if (!experiences.empty())  // where the map starts
    cv::circle(plot, Axes::fixed(axes.to_px(experiences[0].x, experiences[0].y) - offset),
               (radius + 3) * 16, kStartColour, 2, cv::LINE_AA, 4);

  // Semantic objects: one colour per label, in order of first appearance.
  std::vector<std::string> labels;
  const cv::Scalar palette[] = {{0, 160, 0}, {200, 0, 200}, {0, 140, 255}, {160, 100, 0},
                                {0, 0, 0},   {120, 60, 20}, {0, 200, 200}, {90, 90, 90}};
  const double ray_m = 0.04 * std::max(half_w, half_h) * 2;
  for (const PlottedObject& o : objects) {
    auto it = std::find(labels.begin(), labels.end(), o.label);
    if (it == labels.end()) it = labels.insert(labels.end(), o.label);
    const cv::Scalar colour = palette[(it - labels.begin()) % 8];
    if (o.place.has_range) {
      const cv::Point2d c = axes.to_px(o.place.x, o.place.y) - offset;
      cv::rectangle(plot, Axes::fixed(c - cv::Point2d(3, 3)), Axes::fixed(c + cv::Point2d(3, 3)),
                    colour, cv::FILLED, cv::LINE_AA, 4);
    } else {
      const cv::Point2d a = axes.to_px(o.place.x, o.place.y) - offset;
      const cv::Point2d b = axes.to_px(o.place.x + ray_m * std::cos(o.place.th),
                                       o.place.y + ray_m * std::sin(o.place.th)) -
                            offset;
      cv::line(plot, Axes::fixed(a), Axes::fixed(b), colour, 1, cv::LINE_AA, 4);
    }
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {  // legend, top right of the plot area
    const cv::Point at(area.x + area.width - 150, area.y + 18 + 18 * static_cast<int>(i));
    cv::rectangle(img, cv::Rect(at.x, at.y - 9, 10, 10), palette[i % 8], cv::FILLED);
    text(img, labels[i], {at.x + 16, at.y}, Align::kLeft);
  }

  if (!ground_truth.empty()) {  // legend, top left of the plot area
    const cv::Rect box(area.x + 8, area.y + 8, 150, 42);
    cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(160, 160, 160), 1);
    cv::line(img, {box.x + 8, box.y + 14}, {box.x + 28, box.y + 14}, kTruthColour, 2, cv::LINE_AA);
    text(img, "ground truth", {box.x + 36, box.y + 18}, Align::kLeft, 0.42);
    cv::line(img, {box.x + 8, box.y + 31}, {box.x + 28, box.y + 31}, kLinkColour, 1, cv::LINE_AA);
    cv::circle(img, {box.x + 18, box.y + 31}, 3, kExpColour, cv::FILLED, cv::LINE_AA);
    text(img, "experience map", {box.x + 36, box.y + 35}, Align::kLeft, 0.42);
  }

  std::string title = "Experience map: " + plural(experiences.size(), "experience") + ", " +
                      plural(links.size(), "link");
  if (!objects.empty()) title += ", " + plural(objects.size(), "object");
  text(img, title, {size_px / 2, 24}, Align::kCentre, 0.6, 1);
  if (experiences.empty())
    text(img, "(empty)", {area.x + area.width / 2, area.y + area.height / 2}, Align::kCentre, 0.6);
  save_png(img, path);
}

std::vector<PlottedObject> plotted_objects(const ExperienceMap& map) {
  std::vector<PlottedObject> out;
  out.reserve(map.objects().size());
  for (const MapObject& o : map.objects()) out.push_back({map.place(o), o.label});
  return out;
}

void write_template_plot_png(const std::vector<TemplatePoint>& points, const std::string& path,
                             int width_px, int height_px) {
  check_size(width_px, height_px, "template plot");
  cv::Mat img(height_px, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect area(kLeft, kTop, width_px - kLeft - kRight, height_px - kTop - kBottom);

  std::size_t max_frame = 0;
  int max_id = 0, min_id = 0;
  std::size_t n_new = 0;
  for (const TemplatePoint& p : points) {
    max_frame = std::max(max_frame, p.frame);
    max_id = std::max(max_id, p.template_id);
    min_id = std::min(min_id, p.template_id);
    n_new += p.is_new ? 1 : 0;
  }
  // Small padding so points on the range ends are not drawn on the frame.
  const double fx = std::max<double>(1.0, static_cast<double>(max_frame));
  const double fy = std::max(1.0, static_cast<double>(max_id - min_id));
  const Axes axes{area, -0.02 * fx, fx * 1.02, min_id - 0.03 * fy, min_id + 1.03 * fy, 1.0};
  axes.draw(img, "frame", "template id");

  cv::Mat plot = img(area);
  const cv::Point2d offset(area.x, area.y);
  const int radius = points.size() > 5000 ? 1 : 2;
  // Matched first so the (rarer) new-template marks stay visible on top.
  for (int pass = 0; pass < 2; ++pass) {
    for (const TemplatePoint& p : points) {
      if (p.is_new != (pass == 1)) continue;
      cv::circle(plot,
                 Axes::fixed(axes.to_px(static_cast<double>(p.frame), p.template_id) - offset),
                 radius * 16, p.is_new ? kNewColour : kMatchedColour, cv::FILLED, cv::LINE_AA, 4);
    }
  }

  // Legend, top left inside the plot area (templates grow with frames, so that corner is empty).
  const cv::Rect box(area.x + 10, area.y + 10, 210, 46);
  cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, box, cv::Scalar(160, 160, 160), 1);
  cv::circle(img, {box.x + 14, box.y + 15}, 4, kNewColour, cv::FILLED, cv::LINE_AA);
  text(img, "new template (" + std::to_string(n_new) + ")", {box.x + 26, box.y + 20}, Align::kLeft,
       0.42);
  cv::circle(img, {box.x + 14, box.y + 33}, 4, kMatchedColour, cv::FILLED, cv::LINE_AA);
  text(img, "re-recognised (" + std::to_string(points.size() - n_new) + ")",
       {box.x + 26, box.y + 38}, Align::kLeft, 0.42);

  const std::string title = "View templates: " + plural(n_new, "new template") + " over " +
                            plural(points.empty() ? 0 : max_frame + 1, "frame");
  text(img, title, {width_px / 2, 24}, Align::kCentre, 0.6, 1);
  save_png(img, path);
}

}  // namespace ratslam
