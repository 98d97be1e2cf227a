#include "store/retrieval_index_file.hpp"

#include <spdlog/spdlog.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "io/atomic_file.hpp"
#include "sequence_matching/sequence_index.hpp"
#include "store/row_checksum.hpp"

namespace ratslam::store {
namespace {

constexpr const char* kFormat = "ratslam retrieval index 1";

struct Header {
  std::size_t dimension = 0, frames = 0;
  sequence_matching::SequenceIndex::GraphState graph;
  std::uint64_t vectors_fnv = 0, graph_bytes = 0, graph_fnv = 0;
};

std::string hex(std::uint64_t v) {
  std::ostringstream out;
  out << std::hex << v;
  return out.str();
}

// The FNV-1a of a file and its size; false when it cannot be read.
bool file_checksum(const std::string& path, std::uint64_t* bytes, std::uint64_t* hash) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::vector<char> buffer(1 << 20);
  *bytes = 0;
  *hash = fnv1a_64(nullptr, 0);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    *hash = fnv1a_64(buffer.data(), got, *hash);
    *bytes += got;
  }
  return in.eof();
}

std::uint64_t vectors_checksum(const sequence_matching::SequenceIndex& index, std::size_t frames) {
  return fnv1a_64(index.frame_vectors(), frames * index.dimension());
}

// One "key value" line a key; the first line is the format.
std::map<std::string, std::string> read_fields(std::istream& in, std::string* format) {
  std::map<std::string, std::string> fields;
  std::getline(in, *format);
  std::string line;
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    if (space == std::string::npos) throw std::invalid_argument("a line without a value: " + line);
    fields[line.substr(0, space)] = line.substr(space + 1);
  }
  return fields;
}

std::uint64_t number(const std::map<std::string, std::string>& fields, const std::string& key,
                     int base = 10) {
  const auto it = fields.find(key);
  if (it == fields.end()) throw std::invalid_argument("no " + key);
  std::size_t used = 0;
  std::uint64_t v = 0;
  try {
    v = std::stoull(it->second, &used, base);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size())
    throw std::invalid_argument(key + " is not a number: " + it->second);
  return v;
}

Header parse(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot be read");
  std::string format;
  const auto fields = read_fields(in, &format);
  if (format != kFormat) throw std::invalid_argument("not a '" + std::string(kFormat) + "' file");
  Header h;
  h.dimension = number(fields, "dimension");
  h.frames = number(fields, "frames");
  h.graph.retrievable = number(fields, "retrievable");
  h.graph.capacity = number(fields, "capacity");
  h.vectors_fnv = number(fields, "vectors_fnv1a", 16);
  h.graph_bytes = number(fields, "graph_bytes");
  h.graph_fnv = number(fields, "graph_fnv1a", 16);
  const auto generator = fields.find("level_generator");
  if (generator == fields.end()) throw std::invalid_argument("no level_generator");
  h.graph.level_generator = generator->second;
  return h;
}

}  // namespace

std::string retrieval_index_header_path(const std::string& store_path) {
  return store_path + ".index";
}

std::string retrieval_index_graph_path(const std::string& store_path) {
  return store_path + ".index.graph";
}

bool save_retrieval_index(const std::string& store_path, const RatSlamSystem& system) {
  const sequence_matching::SequenceIndex* index = system.view_cells().retrieval_index();
  if (!index || index->retrievable() == 0) return false;
  const std::string graph_path = retrieval_index_graph_path(store_path);
  const std::string partial = graph_path + ".partial";
  Header h;
  h.graph = index->save_graph(partial);
  std::error_code error;
  if (!file_checksum(partial, &h.graph_bytes, &h.graph_fnv) || h.graph_bytes == 0) {
    std::filesystem::remove(partial, error);
    throw std::runtime_error(partial + ": the retrieval index's graph could not be written");
  }
  std::filesystem::rename(partial, graph_path, error);
  if (error) {
    std::filesystem::remove(partial, error);
    throw std::runtime_error(graph_path + ": cannot be written (" + error.message() + ")");
  }
  AtomicFile header(retrieval_index_header_path(store_path));
  header.stream() << kFormat << "\n"
                  << "dimension " << index->dimension() << "\n"
                  << "frames " << index->frames() << "\n"
                  << "retrievable " << h.graph.retrievable << "\n"
                  << "capacity " << h.graph.capacity << "\n"
                  << "vectors_fnv1a " << hex(vectors_checksum(*index, h.graph.retrievable)) << "\n"
                  << "graph_bytes " << h.graph_bytes << "\n"
                  << "graph_fnv1a " << hex(h.graph_fnv) << "\n"
                  << "level_generator " << h.graph.level_generator << "\n";
  header.commit();
  return true;
}

RetrievalIndexLoad load_retrieval_index(const std::string& store_path, RatSlamSystem& system,
                                        std::size_t exclude_recent) {
  RetrievalIndexLoad result;
  sequence_matching::SequenceIndex* index = system.view_cells().retrieval_index();
  const std::string header_path = retrieval_index_header_path(store_path);
  std::error_code error;
  if (!index || !std::filesystem::exists(header_path, error)) return result;
  try {
    const Header h = parse(header_path);
    if (h.dimension != index->dimension() || h.frames != static_cast<std::size_t>(index->frames()))
      throw std::invalid_argument("made for " + std::to_string(h.dimension) + "-value vectors, " +
                                  std::to_string(h.frames) + " frames an end; this index has " +
                                  std::to_string(index->dimension()) + ", " +
                                  std::to_string(index->frames()));
    const std::size_t stored = index->frames_stored();
    const std::size_t next_ends = stored > exclude_recent ? stored - exclude_recent : 0;
    if (h.graph.retrievable > next_ends)
      throw std::invalid_argument("it holds " + std::to_string(h.graph.retrievable) +
                                  " ends; the next search of these " + std::to_string(stored) +
                                  " frames has " + std::to_string(next_ends));
    if (vectors_checksum(*index, h.graph.retrievable) != h.vectors_fnv)
      throw std::invalid_argument("it was built on other frames than the store's first " +
                                  std::to_string(h.graph.retrievable));
    const std::string graph_path = retrieval_index_graph_path(store_path);
    std::uint64_t bytes = 0, hash = 0;
    if (!file_checksum(graph_path, &bytes, &hash))
      throw std::invalid_argument(graph_path + " cannot be read");
    if (bytes != h.graph_bytes || hash != h.graph_fnv)
      throw std::invalid_argument(graph_path + " is not the graph the header names");
    index->load_graph(graph_path, h.graph);
    result.loaded = true;
  } catch (const std::exception& e) {
    result.why_not = e.what();
    spdlog::warn("{}: not used ({}); the sequence index is rebuilt from the stored frames",
                 header_path, result.why_not);
  }
  return result;
}

}  // namespace ratslam::store
