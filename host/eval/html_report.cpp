#include "eval/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "eval/trajectory_error.hpp"
#include "io/atomic_file.hpp"

namespace ratslam::eval {
namespace {

namespace fs = std::filesystem;

const char* const kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string fmt(double v, int precision = 3) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << v;
  return out.str();
}

std::string num(double v) {
  std::ostringstream out;
  out << std::setprecision(6) << v;
  return out.str();
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

// Round tick steps of 1, 2 or 5 x 10^k giving about `count` ticks over [lo, hi].
std::vector<double> ticks(double lo, double hi, int count = 6) {
  std::vector<double> t;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step)
    t.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
  return t;
}

// A plot area with data ranges; maps data to pixels and draws axes, ticks and labels.
struct Axes {
  double x0, x1, y0, y1;
  int width = 640, height = 420;
  int left = 60, right = 20, top = 30, bottom = 50;
  double px(double x) const { return left + (x - x0) / (x1 - x0) * (width - left - right); }
  double py(double y) const {
    return height - bottom - (y - y0) / (y1 - y0) * (height - top - bottom);
  }

  std::string open(const std::string& cls, const std::string& title) const {
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"" << cls << "\" width=\"" << width
      << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << " " << height << "\">"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>"
      << "<text x=\"" << width / 2 << "\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">"
      << esc(title) << "</text>";
    return s.str();
  }

  std::string frame(const std::string& xlabel, const std::string& ylabel) const {
    std::ostringstream s;
    s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << width - left - right
      << "\" height=\"" << height - top - bottom << "\" fill=\"none\" stroke=\"#333\"/>";
    for (double t : ticks(x0, x1))
      s << "<line x1=\"" << num(px(t)) << "\" y1=\"" << height - bottom << "\" x2=\"" << num(px(t))
        << "\" y2=\"" << height - bottom + 5 << "\" stroke=\"#333\"/><text x=\"" << num(px(t))
        << "\" y=\"" << height - bottom + 18 << "\" text-anchor=\"middle\" font-size=\"11\">"
        << num(t) << "</text>";
    for (double t : ticks(y0, y1))
      s << "<line x1=\"" << left - 5 << "\" y1=\"" << num(py(t)) << "\" x2=\"" << left << "\" y2=\""
        << num(py(t)) << "\" stroke=\"#333\"/><text x=\"" << left - 8 << "\" y=\"" << num(py(t) + 4)
        << "\" text-anchor=\"end\" font-size=\"11\">" << num(t) << "</text>";
    s << "<text x=\"" << (left + width - right) / 2 << "\" y=\"" << height - 10
      << "\" text-anchor=\"middle\" font-size=\"12\">" << esc(xlabel) << "</text>"
      << "<text transform=\"translate(14," << (top + height - bottom) / 2
      << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" << esc(ylabel) << "</text>";
    return s.str();
  }
};

std::string legend(const std::vector<std::pair<std::string, std::string>>& items, int x, int y) {
  std::ostringstream s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int yy = y + static_cast<int>(i) * 16;
    s << "<rect x=\"" << x << "\" y=\"" << yy - 9 << "\" width=\"10\" height=\"10\" fill=\""
      << items[i].second << "\"/><text x=\"" << x + 14 << "\" y=\"" << yy << "\" font-size=\"11\">"
      << esc(items[i].first) << "</text>";
  }
  return s.str();
}

// Calls parse(fields) for every data row of a CSV file with a header line; a row with fewer
// than min_fields (or, if exact, other than min_fields) fields, or one whose parse throws, is an
// error naming the file and line.
template <typename Parse>
void for_each_csv_row(const std::string& path, std::size_t min_fields, bool exact, Parse parse) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 || line.empty()) continue;
    const auto f = split_csv_line(line);
    if (f.size() < min_fields || (exact && f.size() != min_fields))
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected " +
                               std::to_string(min_fields) + " fields, got " +
                               std::to_string(f.size()));
    try {
      parse(f);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": bad number");
    }
  }
}

std::vector<PrPoint> read_pr_csv(const std::string& path) {
  std::vector<PrPoint> curve;
  for_each_csv_row(path, 8, false, [&](const std::vector<std::string>& f) {
    PrPoint p;
    p.threshold = std::stod(f[0]);
    p.precision = std::stod(f[1]);
    p.recall = std::stod(f[2]);
    p.f1 = std::stod(f[3]);
    p.counts.true_matches = std::stoul(f[4]);
    p.counts.false_matches = std::stoul(f[5]);
    p.counts.positives = std::stoul(f[6]);
    p.counts.view_cells = std::stoul(f[7]);
    curve.push_back(p);
  });
  return curve;
}

}  // namespace

std::vector<ReportFrame> read_report_frames(const std::string& path) {
  std::vector<ReportFrame> frames;
  for_each_csv_row(path, 9, true, [&](const std::vector<std::string>& f) {
    ReportFrame r;
    r.frame = std::stoul(f[0]);
    r.segment = std::stoul(f[1]);
    r.template_id = std::stoi(f[3]);
    r.is_new = f[4] == "1";
    r.outcome = f[7];
    frames.push_back(r);
  });
  return frames;
}

std::vector<ReportMapFrame> read_report_map_frames(const std::string& path) {
  std::vector<ReportMapFrame> frames;
  for_each_csv_row(path, 5, true, [&](const std::vector<std::string>& f) {
    ReportMapFrame r;
    r.frame = std::stoul(f[0]);
    r.segment = std::stoul(f[1]);
    r.experience_id = std::stoi(f[2]);
    r.maker_frame = std::stoll(f[3]);
    r.placement = f[4];
    frames.push_back(r);
  });
  return frames;
}

ReportMap read_report_map(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  ReportMap map;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    std::map<int, std::size_t> index;
    for (const auto& e : j.at("experiences")) {
      index[e.at("id").get<int>()] = map.nodes.size();
      map.nodes.emplace_back(e.at("x").get<double>(), e.at("y").get<double>());
    }
    for (const auto& l : j.at("links")) {
      const auto a = index.find(l.at("from").get<int>()), b = index.find(l.at("to").get<int>());
      if (a != index.end() && b != index.end()) map.links.emplace_back(a->second, b->second);
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("malformed experience map '" + path + "': " + e.what());
  }
  return map;
}

namespace {

nlohmann::json read_run_summary(const fs::path& run) {
  const fs::path path = run / "summary.json";
  std::ifstream in(path);
  if (!in) return nlohmann::json::object();
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("malformed '" + path.string() + "': " + e.what());
  }
}

}  // namespace

ReportMap read_report_run(const std::string& run_dir) {
  const fs::path run(run_dir);
  ReportMap map = read_report_map((run / "experience_map.json").string());
  const fs::path csv = run / "trajectory.csv";
  const nlohmann::json summary = read_run_summary(run);
  if (!fs::exists(csv) || !summary.contains("ate_alignment")) return map;
  RigidAlignment a;
  try {
    const auto& j = summary.at("ate_alignment");
    a = {j.at("rotation_rad").get<double>(), j.at("tx_m").get<double>(),
         j.at("ty_m").get<double>()};
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("malformed ate_alignment in '" + (run / "summary.json").string() +
                             "': " + e.what());
  }
  const RigidAlignment to_map = inverse_alignment(a);
  for_each_csv_row(csv.string(), 6, true, [&](const std::vector<std::string>& f) {
    const TimedPosition p =
        apply_alignment(to_map, {std::stod(f[0]), std::stod(f[1]), std::stod(f[2])});
    map.ground_truth.emplace_back(p.x, p.y);
  });
  return map;
}

std::string trajectory_accuracy_html(const std::string& run_dir) {
  const nlohmann::json s = read_run_summary(fs::path(run_dir));
  if (!s.contains("ate_rmse_m")) return "";
  std::ostringstream html;
  html << "<table class=\"ate\"><tr><th>absolute trajectory error (RMSE, m, after rigid "
          "alignment)</th><th>final map</th><th>online</th><th>dead reckoning</th>"
          "<th>ground-truth times</th></tr>\n<tr><td>"
       << esc(run_dir) << "</td><td>" << fmt(s.value("ate_rmse_m", 0.0)) << "</td><td>"
       << fmt(s.value("ate_rmse_online_m", 0.0)) << "</td><td>"
       << fmt(s.value("ate_rmse_dead_reckoning_m", 0.0)) << "</td><td>" << s.value("ate_points", 0)
       << "</td></tr></table>\n";
  return html.str();
}

std::string pr_curves_svg(const std::vector<std::string>& names,
                          const std::vector<std::vector<PrPoint>>& curves) {
  Axes ax{0.0, 1.0, 0.0, 1.0};
  std::ostringstream s;
  s << ax.open("pr-curves", "Precision-recall") << ax.frame("recall", "precision");
  std::vector<std::pair<std::string, std::string>> items;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const char* colour = kPalette[c % std::size(kPalette)];
    std::vector<PrPoint> pts;
    for (const PrPoint& p : curves[c])
      if (p.counts.true_matches + p.counts.false_matches > 0) pts.push_back(p);
    std::sort(pts.begin(), pts.end(), [](const PrPoint& a, const PrPoint& b) {
      return a.recall != b.recall ? a.recall < b.recall : a.precision > b.precision;
    });
    s << "<polyline class=\"pr-curve\" fill=\"none\" stroke-width=\"2\" stroke=\"" << colour
      << "\" points=\"";
    for (const PrPoint& p : pts) s << num(ax.px(p.recall)) << "," << num(ax.py(p.precision)) << " ";
    s << "\"/>";
    for (const PrPoint& p : pts)
      s << "<circle cx=\"" << num(ax.px(p.recall)) << "\" cy=\"" << num(ax.py(p.precision))
        << "\" r=\"2.5\" fill=\"" << colour << "\"><title>threshold " << num(p.threshold) << ": P "
        << fmt(p.precision) << ", R " << fmt(p.recall) << ", F1 " << fmt(p.f1)
        << "</title></circle>";
    items.emplace_back(c < names.size() ? names[c] : "config", colour);
  }
  s << legend(items, ax.width - ax.right - 200, ax.top + 16) << "</svg>";
  return s.str();
}

std::string recall_at_n_svg(const std::vector<ReportRecallCurve>& curves) {
  double max_n = 1.0;
  for (const ReportRecallCurve& c : curves)
    for (const auto& [n, r] : c.points) max_n = std::max(max_n, static_cast<double>(n));
  Axes ax{0.0, max_n, 0.0, 1.0};
  std::ostringstream s;
  s << ax.open("recall-at-n", "Recall@N") << ax.frame("N (candidates ranked)", "Recall@N");
  std::vector<std::pair<std::string, std::string>> items;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const char* colour = kPalette[c % std::size(kPalette)];
    s << "<polyline class=\"recall-curve\" fill=\"none\" stroke-width=\"2\" stroke=\"" << colour
      << "\" points=\"";
    for (const auto& [n, r] : curves[c].points)
      s << num(ax.px(static_cast<double>(n))) << "," << num(ax.py(r)) << " ";
    s << "\"/>";
    for (const auto& [n, r] : curves[c].points)
      s << "<circle cx=\"" << num(ax.px(static_cast<double>(n))) << "\" cy=\"" << num(ax.py(r))
        << "\" r=\"3\" fill=\"" << colour << "\"><title>R@" << n << " " << fmt(r)
        << "</title></circle>";
    items.emplace_back(curves[c].name, colour);
  }
  s << legend(items, ax.width - ax.right - 200, ax.height - ax.bottom - 16 * items.size())
    << "</svg>";
  return s.str();
}

std::string template_plot_svg(const std::vector<ReportFrame>& frames) {
  double max_frame = 1.0, max_id = 1.0;
  for (const ReportFrame& f : frames) {
    max_frame = std::max(max_frame, static_cast<double>(f.frame));
    max_id = std::max(max_id, static_cast<double>(f.template_id));
  }
  Axes ax{0.0, max_frame, 0.0, max_id};
  ax.width = 900;
  std::ostringstream s;
  s << ax.open("template-plot", "Template id against frame") << ax.frame("frame", "template id");
  for (std::size_t i = 1; i < frames.size(); ++i)
    if (frames[i].segment != frames[i - 1].segment)
      s << "<line x1=\"" << num(ax.px(frames[i].frame)) << "\" y1=\"" << ax.top << "\" x2=\""
        << num(ax.px(frames[i].frame)) << "\" y2=\"" << ax.height - ax.bottom
        << "\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>";
  auto colour_of = [](const std::string& outcome) {
    if (outcome == "true") return "#2ca02c";
    if (outcome == "false") return "#d62728";
    if (outcome == "not_loop") return "#1f77b4";
    return "#bbbbbb";
  };
  for (const ReportFrame& f : frames)
    s << "<circle class=\"tp-" << esc(f.outcome) << "\" cx=\"" << num(ax.px(f.frame)) << "\" cy=\""
      << num(ax.py(f.template_id)) << "\" r=\""
      << (f.outcome == "true" || f.outcome == "false" ? 2.5 : 1.6) << "\" fill=\""
      << colour_of(f.outcome) << "\"/>";
  s << legend({{"new template", "#bbbbbb"},
               {"match, not a loop closure", "#1f77b4"},
               {"true loop closure", "#2ca02c"},
               {"false loop closure", "#d62728"}},
              ax.left + 10, ax.top + 16)
    << "</svg>";
  return s.str();
}

std::string map_placement_svg(const std::vector<ReportMapFrame>& frames) {
  double max_frame = 1.0;
  for (const ReportMapFrame& f : frames)
    max_frame = std::max(max_frame, static_cast<double>(f.frame));
  Axes ax{0.0, max_frame, 0.0, max_frame};
  ax.width = 900;
  std::ostringstream s;
  s << ax.open("map-placement", "Which experience each frame sits on")
    << ax.frame("frame", "frame that made its experience");
  auto colour_of = [](const std::string& placement) {
    if (placement == "localised") return "#2ca02c";
    if (placement == "wrong") return "#d62728";
    if (placement == "new") return "#ff9f00";
    return "#bbbbbb";
  };
  for (const ReportMapFrame& f : frames) {
    if (f.maker_frame < 0) continue;
    s << "<circle class=\"mp-" << esc(f.placement) << "\" cx=\"" << num(ax.px(f.frame))
      << "\" cy=\"" << num(ax.py(static_cast<double>(f.maker_frame))) << "\" r=\"1.8\" fill=\""
      << colour_of(f.placement) << "\"/>";
  }
  s << legend({{"no true place", "#bbbbbb"},
               {"on the map at the true place", "#2ca02c"},
               {"at a wrong place", "#d62728"},
               {"new experience", "#ff9f00"}},
              ax.left + 10, ax.top + 16)
    << "</svg>";
  return s.str();
}

std::string experience_map_svg(const ReportMap& map) {
  double xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  if (!map.nodes.empty()) {
    xmin = xmax = map.nodes[0].first;
    ymin = ymax = map.nodes[0].second;
    for (const auto& [x, y] : map.nodes) {
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
    for (const auto& [x, y] : map.ground_truth) {
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
  }
  // Equal aspect: pad the shorter side so one metre is as long on both axes.
  Axes ax{0, 1, 0, 1};
  ax.width = 560;
  ax.height = 560;
  const double span = std::max({xmax - xmin, ymax - ymin, 1e-6}) * 1.05;
  const double cx = (xmin + xmax) / 2, cy = (ymin + ymax) / 2;
  ax.x0 = cx - span / 2;
  ax.x1 = cx + span / 2;
  ax.y0 = cy - span / 2;
  ax.y1 = cy + span / 2;
  ax.right = ax.width - ax.left - (ax.height - ax.top - ax.bottom);  // square plot area
  std::ostringstream s;
  s << ax.open("experience-map", "Experience map (" + std::to_string(map.nodes.size()) +
                                     " experiences, " + std::to_string(map.links.size()) +
                                     " links)")
    << ax.frame("x (m)", "y (m)");
  if (!map.ground_truth.empty()) {  // under the map, as in map.png
    s << "<polyline class=\"ground-truth\" fill=\"none\" stroke=\"#ff9f00\" "
         "stroke-width=\"2\" points=\"";
    for (const auto& [x, y] : map.ground_truth) s << num(ax.px(x)) << ',' << num(ax.py(y)) << ' ';
    s << "\"/>";
  }
  for (const auto& [a, b] : map.links)
    s << "<line x1=\"" << num(ax.px(map.nodes[a].first)) << "\" y1=\""
      << num(ax.py(map.nodes[a].second)) << "\" x2=\"" << num(ax.px(map.nodes[b].first))
      << "\" y2=\"" << num(ax.py(map.nodes[b].second)) << "\" stroke=\"#1f77b4\"/>";
  for (const auto& [x, y] : map.nodes)
    s << "<circle cx=\"" << num(ax.px(x)) << "\" cy=\"" << num(ax.py(y))
      << "\" r=\"1.8\" fill=\"#d62728\"/>";
  if (!map.ground_truth.empty())
    s << legend({{"ground truth", "#ff9f00"}, {"experience map", "#1f77b4"}}, ax.left + 10,
                ax.top + 16);
  s << "</svg>";
  return s.str();
}

namespace {

// The Recall@N table and plot of the configurations that rank (summary.json's "recall_at_n");
// "" when none does.
std::string recall_at_n_section(const nlohmann::json& configs) {
  std::vector<ReportRecallCurve> recalls;
  for (const auto& c : configs) {
    if (!c.contains("recall_at_n") || !c["recall_at_n"].is_array()) continue;
    ReportRecallCurve curve;
    curve.name = c.value("name", std::string("config"));
    for (const auto& p : c["recall_at_n"])
      curve.points.emplace_back(p.value("n", std::size_t{0}), p.value("recall", 0.0));
    recalls.push_back(std::move(curve));
  }
  if (recalls.empty()) return "";
  std::ostringstream html;
  html << "<h2>Recall@N</h2>\n<p>A query's candidates (earlier frames it may close a loop onto, "
          "or the references) ranked by the front end's distance; a hit when one of the N best "
          "is a true place (docs/results.md).</p>\n<table id=\"recall_at_n\"><tr>"
          "<th>configuration</th>";
  for (const auto& [n, r] : recalls.front().points) html << "<th>R@" << n << "</th>";
  html << "</tr>\n";
  for (const ReportRecallCurve& c : recalls) {
    html << "<tr><td>" << esc(c.name) << "</td>";
    for (const auto& [n, r] : c.points) html << "<td>" << fmt(r) << "</td>";
    html << "</tr>\n";
  }
  html << "</table>\n" << recall_at_n_svg(recalls) << "\n";
  return html.str();
}

}  // namespace

// long: the report page written top to bottom, one section after another (summary, warnings,
// experience-level loops, the map, each configuration).
std::string render_report_html(const std::string& eval_dir, const std::string& run_dir) {
  const fs::path dir(eval_dir);
  const fs::path summary_path = dir / "summary.json";
  std::ifstream in(summary_path);
  if (!in)
    throw std::runtime_error("no evaluation in '" + eval_dir + "': cannot read " +
                             summary_path.string());
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("malformed '" + summary_path.string() + "': " + e.what());
  }
  if (!summary.contains("configs") || !summary["configs"].is_array())
    throw std::runtime_error("'" + summary_path.string() + "' has no \"configs\" array");

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       << "<title>RatSLAM evaluation</title><style>"
       << "body{font-family:sans-serif;margin:24px;color:#222}"
       << "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;"
       << "text-align:right}th{background:#f3f3f3}td:first-child{text-align:left}"
       << "svg{margin:8px 8px 8px 0;border:1px solid #eee}</style></head><body>\n"
       << "<h1>RatSLAM loop-closure evaluation</h1>\n<p>"
       << esc(summary.value("frames", nlohmann::json(0)).dump()) << " frames, "
       << esc(summary.value("positives", nlohmann::json(0)).dump())
       << " with a true place to close a loop onto";
  if (summary.contains("ground_truth"))
    html << "; ground truth " << esc(summary["ground_truth"].dump());
  if (summary.value("perturbation", std::string()) != "")
    html << "; perturbation <code>" << esc(summary["perturbation"].get<std::string>()) << "</code>";
  html << ". Recall = true loop closures / frames with a true place; precision = true / all "
          "loop closures.</p>\n<h2>Summary</h2>\n<table id=\"summary\"><tr><th>configuration</th>"
          "<th>best F1</th><th>precision at best F1</th><th>recall at best F1</th>"
          "<th>recall at 100% precision</th><th>AUC</th><th>threshold at best F1</th>"
          "<th>view cells</th></tr>\n";
  std::vector<std::string> names;
  std::vector<std::vector<PrPoint>> curves;
  for (const auto& c : summary["configs"]) {
    const std::string name = c.value("name", std::string("config"));
    html << "<tr><td>" << esc(name) << "</td><td>" << fmt(c.value("best_f1", 0.0)) << "</td><td>"
         << fmt(c.value("precision_at_best_f1", 0.0)) << "</td><td>"
         << fmt(c.value("recall_at_best_f1", 0.0)) << "</td><td>"
         << fmt(c.value("recall_at_100_precision", 0.0)) << "</td><td>" << fmt(c.value("auc", 0.0))
         << "</td><td>" << fmt(c.value("threshold_at_best_f1", 0.0), 4) << "</td><td>"
         << c.value("view_cells", 0) << "</td></tr>\n";
    names.push_back(name);
    const fs::path pr = dir / ("pr_" + name + ".csv");
    if (fs::exists(pr)) {
      curves.push_back(read_pr_csv(pr.string()));
    } else {  // summary.json only: a point with precision 1 and recall 0 had no loop closure
      std::vector<PrPoint> curve;
      for (const auto& p : c.value("curve", nlohmann::json::array())) {
        PrPoint q;
        q.threshold = p.value("threshold", 0.0);
        q.precision = p.value("precision", 0.0);
        q.recall = p.value("recall", 0.0);
        q.f1 = p.value("f1", 0.0);
        q.counts.true_matches = q.recall > 0 ? 1 : 0;
        q.counts.false_matches = q.precision < 1 ? 1 : 0;
        curve.push_back(q);
      }
      curves.push_back(curve);
    }
  }
  html << "</table>\n";
  // Best points that say little (eval/result_warnings.hpp), where the reader sees the figures.
  for (const auto& c : summary["configs"])
    for (const auto& w : c.value("warnings", nlohmann::json::array()))
      html << "<p class=\"warning\">Warning, " << esc(c.value("name", std::string("config")))
           << ": " << esc(w.get<std::string>()) << "</p>\n";
  // The experience map's own loop closures (full runs only), beside the view cells' figures.
  bool any_experience_loops = false;
  for (const auto& c : summary["configs"])
    any_experience_loops |= c.contains("experience_loop_closures");
  if (any_experience_loops) {
    html << "<h2>Experience-level loop closures</h2>\n<p>Links the experience map closed in the "
            "full run at the best-F1 threshold, judged with the same ground truth (each link "
            "onto the frame that made its experience).</p>\n<table id=\"experience_loops\"><tr>"
            "<th>configuration</th><th>view precision</th><th>view recall</th>"
            "<th>experience precision</th><th>experience recall</th><th>true</th><th>false</th>"
            "<th>experiences</th></tr>\n";
    for (const auto& c : summary["configs"]) {
      if (!c.contains("experience_loop_closures")) continue;
      const auto& x = c["experience_loop_closures"];
      html << "<tr><td>" << esc(c.value("name", std::string("config"))) << "</td><td>"
           << fmt(c.value("precision_at_best_f1", 0.0)) << "</td><td>"
           << fmt(c.value("recall_at_best_f1", 0.0)) << "</td><td>"
           << fmt(c.value("experience_precision", 0.0)) << "</td><td>"
           << fmt(c.value("experience_recall", 0.0)) << "</td><td>" << x.value("true", 0)
           << "</td><td>" << x.value("false", 0) << "</td><td>" << x.value("experiences", 0)
           << "</td></tr>\n";
    }
    html << "</table>\n";
  }
  html << "<h2>Precision-recall curves</h2>\n" << pr_curves_svg(names, curves) << "\n";
  html << recall_at_n_section(summary["configs"]);  // beside the PR curves

  if (!run_dir.empty()) {
    html << "<h2>Experience map of " << esc(run_dir) << "</h2>\n"
         << experience_map_svg(read_report_run(run_dir)) << "\n"
         << trajectory_accuracy_html(run_dir);
  }
  for (const auto& c : summary["configs"]) {
    const std::string name = c.value("name", std::string("config"));
    html << "<h2>" << esc(name) << " at threshold " << fmt(c.value("threshold_at_best_f1", 0.0), 4)
         << "</h2>\n";
    const fs::path frames = dir / ("frames_" + name + ".csv");
    if (fs::exists(frames)) html << template_plot_svg(read_report_frames(frames.string())) << "\n";
    const fs::path map_frames = dir / ("map_frames_" + name + ".csv");
    if (fs::exists(map_frames))
      html << "<p>Map: " << fmt(c.value("map_localised", 0.0)) << " of the frames with a true "
           << "place on the map at the true place, " << fmt(c.value("map_wrong", 0.0))
           << " at a wrong place, " << fmt(c.value("map_new", 0.0))
           << " on a new experience (map precision " << fmt(c.value("map_precision", 0.0))
           << ").</p>\n"
           << map_placement_svg(read_report_map_frames(map_frames.string())) << "\n";
    const std::string run = c.value("run_dir", std::string());
    const fs::path map = dir / run / "experience_map.json";
    if (run_dir.empty() && !run.empty() && fs::exists(map))
      html << experience_map_svg(read_report_run((dir / run).string())) << "\n"
           << trajectory_accuracy_html((dir / run).string());
    else if (c.contains("run_error"))
      html << "<p>No experience map: " << esc(c["run_error"].get<std::string>()) << "</p>\n";
  }
  html << "</body></html>\n";
  return html.str();
}

void write_report(const std::string& eval_dir, const std::string& run_dir,
                  const std::string& out_path) {
  // Checked before anything is written, so a bad path leaves nothing behind.
  std::error_code ec;
  if (fs::is_directory(out_path, ec))
    throw std::runtime_error(out_path + ": is a folder (expected an HTML file path)");
  const fs::path parent = fs::path(out_path).parent_path();
  for (fs::path p = parent; !p.empty(); p = p.parent_path()) {
    if (fs::exists(p, ec)) {
      if (!fs::is_directory(p, ec))
        throw std::runtime_error(out_path + ": " + p.string() + " is not a folder");
      break;
    }
    if (p == p.parent_path()) break;
  }
  const std::string page = render_report_html(eval_dir, run_dir);
  if (!parent.empty()) fs::create_directories(parent);
  write_file_atomically(out_path, page);
}

}  // namespace ratslam::eval
