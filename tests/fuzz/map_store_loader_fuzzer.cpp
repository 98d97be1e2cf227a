// libFuzzer target for the map-store loader: the input bytes are written to a file and opened as
// a map store, then loaded into a system as `ratslam run --resume` and `ratslam localise` do.
// Any input may be rejected, but only with a MapStoreError (or, for a store whose state does not
// fit, the same); a crash, a sanitizer report or another exception type is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "slam/system.hpp"
#include "store/map_store.hpp"

namespace {

// One file per process, reused for every input (libFuzzer runs inputs one after another).
const std::string& store_path() {
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("ratslam_store_fuzz_" + std::to_string(getpid()) + ".db"))
                                      .string();
  return path;
}

void remove_store(const std::string& path) {
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"})
    std::filesystem::remove(path + suffix, ignored);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = store_path();
  remove_store(path);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const ratslam::store::MapStore store = ratslam::store::MapStore::open(path, false);
    ratslam::RatSlamSystem system(store.config());
    store.restore(system);
    store.load_frames();
    store.load_progress();
  } catch (const ratslam::store::MapStoreError&) {
    // A clean rejection naming the problem: what the loader promises.
  }
  remove_store(path);
  return 0;
}
