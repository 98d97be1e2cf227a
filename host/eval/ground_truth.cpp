#include "eval/ground_truth.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <unordered_map>

#include "common/text_fields.hpp"

namespace ratslam::eval {
namespace {

namespace fs = std::filesystem;

// Non-blank lines of a text file with their 1-based line numbers; the first is the header.
std::vector<std::pair<int, std::string>> read_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw GroundTruthError("cannot read ground truth '" + path + "'");
  std::vector<std::pair<int, std::string>> lines;
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    const std::string line = trim_whitespace(raw);
    if (!line.empty()) lines.emplace_back(number, line);
  }
  if (lines.empty()) throw GroundTruthError("ground truth '" + path + "' is empty");
  return lines;
}

std::string where(const std::string& path, int line) { return path + ":" + std::to_string(line); }

std::string file_name(const std::string& path) { return fs::path(path).filename().string(); }

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

CorrespondenceTable read_correspondence_csv(const std::string& path) {
  const auto lines = read_lines(path);
  const std::vector<std::string> header = split_trimmed(lines[0].second, ',');
  if (header.size() < 2 || header[0] != "index")
    throw GroundTruthError(where(path, lines[0].first) +
                           ": expected a header 'index,<traversal>,...', got '" + lines[0].second +
                           "'");
  CorrespondenceTable table;
  table.traversals.assign(header.begin() + 1, header.end());
  for (const std::string& name : table.traversals)
    if (name.empty())
      throw GroundTruthError(where(path, lines[0].first) + ": empty traversal name in the header");
  std::set<long long> seen;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto& [number, line] = lines[i];
    const std::vector<std::string> fields = split_trimmed(line, ',');
    if (fields.size() != header.size())
      throw GroundTruthError(where(path, number) + ": expected " + std::to_string(header.size()) +
                             " fields, got " + std::to_string(fields.size()));
    long long index = 0;
    const std::string& text = fields[0];
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), index);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
      throw GroundTruthError(where(path, number) + ": index '" + text + "' is not an integer");
    // Places are 0, 1, 2, ...; -1 means "unknown" inside LoopGroundTruth, so a negative index
    // would silently drop the row from scoring.
    if (index < 0) throw GroundTruthError(where(path, number) + ": index " + text + " is negative");
    if (!seen.insert(index).second)
      throw GroundTruthError(where(path, number) + ": index " + text + " appears twice");
    table.rows.emplace_back(index, std::vector<std::string>(fields.begin() + 1, fields.end()));
  }
  if (table.rows.empty()) throw GroundTruthError("ground truth '" + path + "' has no rows");
  return table;
}

LoopPairList read_loop_pair_csv(const std::string& path) {
  const auto lines = read_lines(path);
  const std::vector<std::string> header = split_trimmed(lines[0].second, ',');
  if (header.size() != 2)
    throw GroundTruthError(where(path, lines[0].first) +
                           ": expected a header 'query_image,matching_image', got '" +
                           lines[0].second + "'");
  LoopPairList list;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto& [number, line] = lines[i];
    const std::vector<std::string> fields = split_trimmed(line, ',');
    if (fields.size() != 2)
      throw GroundTruthError(where(path, number) + ": expected 2 fields, got " +
                             std::to_string(fields.size()));
    if (fields[0].empty() || fields[1].empty())
      throw GroundTruthError(where(path, number) + ": empty image name");
    list.pairs.emplace_back(fields[0], fields[1]);
    list.lines.push_back(number);
  }
  return list;
}

std::vector<std::pair<std::size_t, std::size_t>> read_loop_matrix(const std::string& path,
                                                                  std::size_t* size) {
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    throw GroundTruthError("cannot decode ground-truth matrix '" + path + "': " + e.what());
  }
  if (m.empty()) throw GroundTruthError("cannot read ground-truth matrix '" + path + "'");
  if (m.rows != m.cols)
    throw GroundTruthError("ground-truth matrix '" + path + "' is " + std::to_string(m.cols) + "x" +
                           std::to_string(m.rows) + ", not square");
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      if (r != c && m.at<unsigned char>(r, c) != 0)
        pairs.emplace_back(static_cast<std::size_t>(r), static_cast<std::size_t>(c));
  if (size) *size = static_cast<std::size_t>(m.rows);
  return pairs;
}

LoopGroundTruth LoopGroundTruth::traversals(std::vector<std::size_t> segments,
                                            std::vector<long long> places, long long tolerance) {
  if (segments.size() != places.size())
    throw std::invalid_argument("LoopGroundTruth: segments and places differ in length");
  LoopGroundTruth t;
  t.kind_ = Kind::kTraversals;
  t.frames_ = segments.size();
  t.tolerance_ = tolerance;
  t.segments_ = std::move(segments);
  t.places_ = std::move(places);
  t.compute_positives();
  return t;
}

LoopGroundTruth LoopGroundTruth::sequence(std::size_t frames,
                                          std::vector<std::pair<std::size_t, std::size_t>> pairs,
                                          std::size_t min_gap, std::size_t tolerance) {
  LoopGroundTruth t;
  t.kind_ = Kind::kSequence;
  t.frames_ = frames;
  t.tolerance_ = static_cast<long long>(tolerance);
  t.min_gap_ = min_gap;
  t.true_refs_.assign(frames, {});
  for (auto [a, b] : pairs) {
    if (a >= frames || b >= frames)
      throw std::invalid_argument("LoopGroundTruth: pair frame out of range");
    if (a == b) continue;
    t.true_refs_[std::max(a, b)].push_back(std::min(a, b));
  }
  for (auto& refs : t.true_refs_) {
    std::sort(refs.begin(), refs.end());
    refs.erase(std::unique(refs.begin(), refs.end()), refs.end());
  }
  t.compute_positives();
  return t;
}

bool LoopGroundTruth::counts(std::size_t query, std::size_t reference) const {
  if (query >= frames_ || reference >= frames_ || reference >= query) return false;
  if (kind_ == Kind::kTraversals)
    return places_[query] >= 0 && segments_[reference] < segments_[query];
  return query - reference >= min_gap_;
}

bool LoopGroundTruth::correct(std::size_t query, std::size_t reference) const {
  if (query >= frames_ || reference >= frames_) return false;
  if (kind_ == Kind::kTraversals) {
    const long long a = places_[query], b = places_[reference];
    return a >= 0 && b >= 0 && (a > b ? a - b : b - a) <= tolerance_;
  }
  // Some true reference r' with |reference - r'| <= tolerance.
  const auto& refs = true_refs_[query];
  const long long lo = static_cast<long long>(reference) - tolerance_;
  auto it = std::lower_bound(refs.begin(), refs.end(),
                             static_cast<std::size_t>(std::max<long long>(lo, 0)));
  return it != refs.end() && *it <= reference + static_cast<std::size_t>(tolerance_);
}

void LoopGroundTruth::compute_positives() {
  positive_.assign(frames_, false);
  if (kind_ == Kind::kTraversals) {
    // Places seen in all earlier traversals, sorted; a frame is positive when one lies within
    // the tolerance of its place.
    std::vector<long long> earlier, current;
    std::size_t segment = frames_ ? segments_[0] : 0;
    for (std::size_t f = 0; f < frames_; ++f) {
      if (segments_[f] != segment) {
        if (segments_[f] < segment)
          throw std::invalid_argument("LoopGroundTruth: traversals must come in order");
        earlier.insert(earlier.end(), current.begin(), current.end());
        std::sort(earlier.begin(), earlier.end());
        current.clear();
        segment = segments_[f];
      }
      const long long p = places_[f];
      if (p < 0) continue;
      current.push_back(p);
      auto it = std::lower_bound(earlier.begin(), earlier.end(), p - tolerance_);
      // *it - p, not p + tolerance_: both are >= 0, so the difference cannot overflow.
      positive_[f] = it != earlier.end() && *it - p <= tolerance_;
    }
    return;
  }
  for (std::size_t q = 0; q < frames_; ++q) {
    if (q < min_gap_) continue;
    // The earliest reference a true pair reaches is r' - tolerance; it must be at most q - gap.
    for (std::size_t r : true_refs_[q]) {
      const std::size_t reach =
          r > static_cast<std::size_t>(tolerance_) ? r - static_cast<std::size_t>(tolerance_) : 0;
      if (reach + min_gap_ <= q) {
        positive_[q] = true;
        break;
      }
    }
  }
}

std::size_t LoopGroundTruth::positives() const {
  return static_cast<std::size_t>(std::count(positive_.begin(), positive_.end(), true));
}

// long: the three ground-truth formats read in one place, each branch short, sharing the
// frame lookup that names a file and line.
LoopGroundTruth LoopGroundTruth::load(const std::string& path,
                                      const std::vector<FrameOrigin>& frames, long long tolerance,
                                      std::size_t min_gap) {
  if (!fs::exists(path)) throw GroundTruthError("ground truth '" + path + "' does not exist");
  const std::string ext = lower_extension(path);
  const bool matrix =
      ext == ".bmp" || ext == ".png" || ext == ".pgm" || ext == ".tif" || ext == ".tiff";
  if (matrix) {
    std::size_t n = 0;
    auto pairs = read_loop_matrix(path, &n);
    if (n != frames.size())
      throw GroundTruthError("ground-truth matrix '" + path + "' is " + std::to_string(n) + "x" +
                             std::to_string(n) + " but the input has " +
                             std::to_string(frames.size()) + " frames");
    return sequence(frames.size(), std::move(pairs), min_gap,
                    static_cast<std::size_t>(std::max<long long>(tolerance, 0)));
  }
  const auto lines = read_lines(path);
  const std::vector<std::string> header = split_trimmed(lines[0].second, ',');
  if (!header.empty() && header[0] == "index") {
    const CorrespondenceTable table = read_correspondence_csv(path);
    // Column of each traversal folder, then place of each (column, file name).
    std::vector<std::unordered_map<std::string, long long>> by_file(table.traversals.size());
    for (const auto& [index, cells] : table.rows)
      for (std::size_t c = 0; c < cells.size(); ++c)
        if (!cells[c].empty()) by_file[c].emplace(file_name(cells[c]), index);
    std::vector<std::size_t> segments;
    std::vector<long long> places;
    for (const FrameOrigin& f : frames) {
      const auto col = std::find(table.traversals.begin(), table.traversals.end(), f.folder);
      if (col == table.traversals.end()) {
        std::string valid;
        for (const auto& n : table.traversals) valid += (valid.empty() ? "" : ", ") + n;
        throw GroundTruthError("image folder '" + f.folder + "' is not a column of ground truth '" +
                               path + "' (columns: " + valid + ")");
      }
      const auto& files = by_file[static_cast<std::size_t>(col - table.traversals.begin())];
      const auto it = files.find(f.file);
      segments.push_back(f.segment);
      places.push_back(it == files.end() ? -1 : it->second);
    }
    return traversals(std::move(segments), std::move(places), tolerance < 0 ? 3 : tolerance);
  }
  const LoopPairList list = read_loop_pair_csv(path);
  std::unordered_map<std::string, std::size_t> frame_of;
  std::set<std::string> ambiguous;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (!frame_of.emplace(frames[i].file, i).second) ambiguous.insert(frames[i].file);
  auto lookup = [&](const std::string& name, int line) {
    const std::string key = file_name(name);
    if (ambiguous.count(key))
      throw GroundTruthError(where(path, line) + ": image '" + name +
                             "' names more than one frame of the input");
    const auto it = frame_of.find(key);
    if (it == frame_of.end())
      throw GroundTruthError(where(path, line) + ": image '" + name + "' is not in the input");
    return it->second;
  };
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < list.pairs.size(); ++i)
    pairs.emplace_back(lookup(list.pairs[i].first, list.lines[i]),
                       lookup(list.pairs[i].second, list.lines[i]));
  return sequence(frames.size(), std::move(pairs), min_gap,
                  static_cast<std::size_t>(std::max<long long>(tolerance, 0)));
}

}  // namespace ratslam::eval
