// The sequence view cells' retrieval index beside a map store, so that a restore need not
// rebuild it (at a million frames the rebuild is one HNSW insertion per frame, about 6 minutes
// on two cores; docs/map-store.md). Two files next to the store `S`:
//   S.index.graph  hnswlib's own file of the graph;
//   S.index        a text header: format, the index's dimension and frames per end, the ends
//                  the graph holds, its slots, the state of hnswlib's level generator, and the
//                  FNV-1a checksums of the frame vectors the graph was built on and of the graph
//                  file (with its size).
// The store itself never depends on them: they are written at the end of a run (after its last
// save), each under a temporary name and renamed; a restore loads them only when the header
// parses, matches the index, the frames it was built on are the first stored frames (the vector
// checksum) and the graph file is the one the header names (size and checksum), and otherwise
// says why in a warning and rebuilds as before. Frames stored after the graph was written (a
// later run killed before its end) are inserted on top with the saved level generator, so the
// graph, and every decision, is the one an uninterrupted run has.
#pragma once

#include <cstddef>
#include <string>

#include "slam/system.hpp"

namespace ratslam::store {

//! The files' paths for the store at `store_path`.
std::string retrieval_index_header_path(const std::string& store_path);
std::string retrieval_index_graph_path(const std::string& store_path);

//! Writes the system's retrieval index beside the store; returns false (writing nothing) when
//! the system has none or nothing in it is retrievable yet. Throws std::runtime_error naming the
//! file when it cannot be written (the files already there are then left as they were or
//! replaced whole, never half-written).
bool save_retrieval_index(const std::string& store_path, const RatSlamSystem& system);

//! What load_retrieval_index did.
struct RetrievalIndexLoad {
  bool loaded = false;  //!< the graph was loaded
  std::string why_not;  //!< empty when loaded or when there were no files; else the reason
};

//! Loads the retrieval index saved beside the store into `system`'s (restored from that store,
//! so its stored frames are replayed), when it belongs to them; see the file comment. A graph
//! may hold no more ends than the next mapping search makes retrievable (the stored frames less
//! `exclude_recent`): one with more (saved after more frames than this store holds) would offer
//! ends the uninterrupted run had not indexed yet.
RetrievalIndexLoad load_retrieval_index(const std::string& store_path, RatSlamSystem& system,
                                        std::size_t exclude_recent);

}  // namespace ratslam::store
