#include "eval/ground_truth.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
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

namespace {

constexpr const char* kReferenceListHeader = "query_index,query_file,ref_indices";

// A non-negative integer field, or a GroundTruthError naming what it is and where.
std::size_t parse_index(const std::string& text, const std::string& what,
                        const std::string& place) {
  std::size_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
    throw GroundTruthError(place + ": " + what + " '" + text + "' is not a non-negative integer");
  return value;
}

bool is_reference_list_header(const std::vector<std::string>& header) {
  return header.size() == 3 && header[0] == "query_index" && header[1] == "query_file" &&
         header[2] == "ref_indices";
}

}  // namespace

std::vector<ReferenceListEntry> read_reference_list_csv(const std::string& path) {
  const auto lines = read_lines(path);
  if (!is_reference_list_header(split_trimmed(lines[0].second, ',')))
    throw GroundTruthError(where(path, lines[0].first) + ": expected a header '" +
                           kReferenceListHeader + "', got '" + lines[0].second + "'");
  std::vector<ReferenceListEntry> entries;
  std::set<std::size_t> seen;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto& [number, line] = lines[i];
    const std::string place = where(path, number);
    const std::vector<std::string> fields = split_trimmed(line, ',');
    if (fields.size() != 3)
      throw GroundTruthError(place + ": expected 3 fields (" + kReferenceListHeader + "), got " +
                             std::to_string(fields.size()));
    ReferenceListEntry e;
    e.line = number;
    e.query_index = parse_index(fields[0], "query_index", place);
    if (!seen.insert(e.query_index).second)
      throw GroundTruthError(place + ": query_index " + fields[0] + " appears twice");
    e.query_file = fields[1];
    for (const std::string& ref : split_trimmed(fields[2], ';'))
      if (!ref.empty()) e.references.push_back(parse_index(ref, "reference index", place));
    if (e.references.empty())
      throw GroundTruthError(place + ": query " + fields[0] +
                             " has an empty reference list (leave a query without true places "
                             "out of the file)");
    entries.push_back(std::move(e));
  }
  if (entries.empty()) throw GroundTruthError("ground truth '" + path + "' has no rows");
  return entries;
}

std::pair<double, double> utm_of_file_name(const std::string& file) {
  // "@east@north@zone@..." (the part before the first '@' is ignored, often empty).
  const std::vector<std::string> fields = split_trimmed(file, '@');
  auto number_at = [&](std::size_t i, double* out) {
    if (i >= fields.size() || fields[i].empty()) return false;
    const std::string& t = fields[i];
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), *out);
    return ec == std::errc() && ptr == t.data() + t.size() && std::isfinite(*out);
  };
  std::pair<double, double> utm;
  if (fields.size() < 4 || !number_at(1, &utm.first) || !number_at(2, &utm.second))
    throw GroundTruthError(
        "image '" + file +
        "' has no UTM coordinates in its name (expected "
        "'@<easting>@<northing>@...', as the VPR dataset downloaders name them)");
  return utm;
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

LoopGroundTruth LoopGroundTruth::reference_lists(std::vector<std::size_t> segments,
                                                 std::vector<std::vector<std::size_t>> true_refs,
                                                 std::vector<bool> scored, std::size_t tolerance) {
  if (segments.size() != true_refs.size() || segments.size() != scored.size())
    throw std::invalid_argument("LoopGroundTruth: segments and reference lists differ in length");
  LoopGroundTruth t;
  t.kind_ = Kind::kReferenceLists;
  t.frames_ = segments.size();
  t.tolerance_ = static_cast<long long>(tolerance);
  for (std::size_t f = 0; f < t.frames_; ++f) {
    if (segments[f] > 1 || (f > 0 && segments[f] < segments[f - 1]))
      throw std::invalid_argument("LoopGroundTruth: references (0) must come before queries (1)");
    auto& refs = true_refs[f];
    for (std::size_t r : refs)
      if (r >= t.frames_ || segments[r] != 0 || segments[f] != 1)
        throw std::invalid_argument("LoopGroundTruth: a true reference that is not a reference");
    std::sort(refs.begin(), refs.end());
    refs.erase(std::unique(refs.begin(), refs.end()), refs.end());
  }
  t.segments_ = std::move(segments);
  t.true_refs_ = std::move(true_refs);
  t.scored_ = std::move(scored);
  t.compute_positives();
  return t;
}

const char* LoopGroundTruth::kind_name() const {
  switch (kind_) {
    case Kind::kTraversals:
      return "traversals";
    case Kind::kSequence:
      return "sequence";
    case Kind::kReferenceLists:
      return "reference_lists";
  }
  return "unknown";
}

bool LoopGroundTruth::counts(std::size_t query, std::size_t reference) const {
  if (query >= frames_ || reference >= frames_ || reference >= query) return false;
  if (kind_ == Kind::kTraversals)
    return places_[query] >= 0 && segments_[reference] < segments_[query];
  if (kind_ == Kind::kReferenceLists)
    return scored_[query] && segments_[reference] == 0 && segments_[query] == 1;
  return query - reference >= min_gap_;
}

bool LoopGroundTruth::correct(std::size_t query, std::size_t reference) const {
  if (query >= frames_ || reference >= frames_) return false;
  if (kind_ == Kind::kTraversals) {
    const long long a = places_[query], b = places_[reference];
    return a >= 0 && b >= 0 && (a > b ? a - b : b - a) <= tolerance_;
  }
  // Some true reference r' with |reference - r'| <= tolerance.
  if (kind_ == Kind::kReferenceLists && segments_[reference] != 0) return false;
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
  if (kind_ == Kind::kReferenceLists) {  // every listed reference is a candidate
    for (std::size_t q = 0; q < frames_; ++q) positive_[q] = !true_refs_[q].empty();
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

namespace {

// The stream's reference frames (segment 0) and query frames (segment 1), in order; anything
// else is an error naming the ground truth.
struct ReferencesAndQueries {
  std::vector<std::size_t> references, queries;  // stream frame indices
  std::vector<std::size_t> segments;             // per frame, 0 or 1
};

ReferencesAndQueries split_references_and_queries(const std::string& path,
                                                  const std::vector<FrameOrigin>& frames) {
  ReferencesAndQueries rq;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const std::size_t s = frames[f].segment;
    if (s > 1)
      throw GroundTruthError("ground truth '" + path +
                             "' lists true references per query: give two image folders, the "
                             "references then the queries (got a third, '" +
                             frames[f].folder + "')");
    (s == 0 ? rq.references : rq.queries).push_back(f);
    rq.segments.push_back(s);
  }
  if (rq.references.empty() || rq.queries.empty())
    throw GroundTruthError("ground truth '" + path +
                           "' lists true references per query: give two image folders, the "
                           "references then the queries");
  return rq;
}

LoopGroundTruth load_reference_list(const std::string& path, const std::vector<FrameOrigin>& frames,
                                    long long tolerance) {
  const std::vector<ReferenceListEntry> entries = read_reference_list_csv(path);
  const ReferencesAndQueries rq = split_references_and_queries(path, frames);
  std::vector<std::vector<std::size_t>> true_refs(frames.size());
  std::vector<bool> scored(frames.size(), false);
  for (const ReferenceListEntry& e : entries) {
    const std::string place = where(path, e.line);
    if (e.query_index >= rq.queries.size())
      throw GroundTruthError(place + ": query_index " + std::to_string(e.query_index) +
                             " is out of range: the query folder has " +
                             std::to_string(rq.queries.size()) + " images");
    const std::size_t q = rq.queries[e.query_index];
    if (!e.query_file.empty() && file_name(e.query_file) != frames[q].file)
      throw GroundTruthError(place + ": query_file '" + e.query_file + "' is not query image " +
                             std::to_string(e.query_index) + " of the query folder (that is '" +
                             frames[q].file + "')");
    scored[q] = true;
    for (std::size_t r : e.references) {
      if (r >= rq.references.size())
        throw GroundTruthError(place + ": reference index " + std::to_string(r) + " of query " +
                               std::to_string(e.query_index) +
                               " is out of range: the reference folder has " +
                               std::to_string(rq.references.size()) + " images");
      true_refs[q].push_back(rq.references[r]);
    }
  }
  return LoopGroundTruth::reference_lists(
      rq.segments, std::move(true_refs), std::move(scored),
      static_cast<std::size_t>(std::max<long long>(tolerance, 0)));
}

// The downloaders' layout: the true references of a query are the database images within
// `radius` metres (UTM easting/northing from the file names).
LoopGroundTruth load_utm_folder(const std::string& path, const std::vector<FrameOrigin>& frames,
                                long long tolerance, double radius) {
  const fs::path dir(path);
  if (!fs::is_directory(dir / "database") || !fs::is_directory(dir / "queries"))
    throw GroundTruthError("ground truth '" + path +
                           "' is a folder but has no 'database' and 'queries' folders (the VPR "
                           "downloaders' layout, UTM coordinates in the file names)");
  if (!(radius > 0) || !std::isfinite(radius))
    throw GroundTruthError("--positive-radius must be a positive number of metres");
  const ReferencesAndQueries rq = split_references_and_queries(path, frames);
  const std::string& ref_folder = frames[rq.references[0]].folder;
  const std::string& query_folder = frames[rq.queries[0]].folder;
  if (ref_folder != "database" || query_folder != "queries")
    throw GroundTruthError("UTM ground truth '" + path +
                           "': give its 'database' folder then its 'queries' folder as the "
                           "images (got '" +
                           ref_folder + "' and '" + query_folder + "')");
  std::vector<std::pair<double, double>> utm(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) utm[f] = utm_of_file_name(frames[f].file);
  std::vector<std::vector<std::size_t>> true_refs(frames.size());
  const double r2 = radius * radius;
  for (std::size_t q : rq.queries)
    for (std::size_t r : rq.references) {
      const double dx = utm[q].first - utm[r].first, dy = utm[q].second - utm[r].second;
      if (dx * dx + dy * dy <= r2) true_refs[q].push_back(r);
    }
  std::vector<bool> scored(frames.size());  // every query has coordinates
  for (std::size_t q : rq.queries) scored[q] = true;
  return LoopGroundTruth::reference_lists(
      rq.segments, std::move(true_refs), std::move(scored),
      static_cast<std::size_t>(std::max<long long>(tolerance, 0)));
}

}  // namespace

// long: the ground-truth formats read in one place, each branch short, sharing the frame lookup
// that names a file and line.
LoopGroundTruth LoopGroundTruth::load(const std::string& path,
                                      const std::vector<FrameOrigin>& frames, long long tolerance,
                                      std::size_t min_gap, double positive_radius) {
  if (!fs::exists(path)) throw GroundTruthError("ground truth '" + path + "' does not exist");
  if (fs::is_directory(path)) return load_utm_folder(path, frames, tolerance, positive_radius);
  const std::string ext = lower_extension(path);
  if (ext == ".npy")  // VPR-Bench's is a pickled object array: never unpickled here
    throw GroundTruthError("ground truth '" + path +
                           "' is a NumPy file (VPR-Bench's ground_truth_new.npy holds pickled "
                           "objects, which ratslam does not read): convert it with `python3 "
                           "tools/vprbench_ground_truth.py " +
                           path +
                           " --query-folder QUERY_FOLDER --out ground_truth.csv` and "
                           "pass the CSV");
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
  if (is_reference_list_header(header)) return load_reference_list(path, frames, tolerance);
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
