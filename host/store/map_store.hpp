// MapStore: a run's whole state in one SQLite file (docs/map-store.md has the schema): view cells,
// pose cells, experiences, links, map objects, the experience selector, the per-frame results,
// the sequence position and visual odometry, the configuration and the front end, and a format
// version. `ratslam run --map` saves into it every few frames, each save one transaction in WAL
// mode, so a crash leaves the last committed save; `--resume` and `ratslam localise` load it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "io/sqlite_database.hpp"
#include "slam/system.hpp"
#include "slam/visual_odometry.hpp"

namespace ratslam::store {

//! The map-store format this program writes and the only one it reads. Raise it with any change
//! to the schema or to a blob's layout. Version 2 added a checksum to every row and the semantic
//! front end; version-1 stores are refused naming their version (docs/map-store.md).
constexpr int kMapStoreFormatVersion = 2;
//! SQLite's application_id of a ratslam map store ("RSMS"): tells one from any other database.
constexpr std::int32_t kMapStoreApplicationId = 0x52534D53;

//! A store that cannot be created, opened, read or written, or that does not fit the run; what()
//! names the file and the problem (newer format, failed integrity check, configuration key...).
class MapStoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! One frame's result as the store keeps it (frames.csv is rebuilt from these on resume).
struct StoredFrame {
  FrameResult result;
  std::string name;  //!< the frame's file name (no folder): a resume checks the input is the same
};

//! Where the sequence runner stands, beyond the system's own state.
struct SequenceProgress {
  int image_width = 0, image_height = 0;  //!< size of the last frame (0 before the first)
  std::size_t segment = 0;                //!< its traversal (folder) of a multi-folder input
  bool visual_odometry = false;           //!< true: motion comes from the images, not a CSV
  VisualOdometryState odometry;           //!< when visual_odometry
};

class MapStore {
 public:
  //! Creates a new store for a run with this configuration and front end ("raw", "hsi", "ft",
  //! "gist", "semantic"); front_end_settings: the front end's own parameters as "key = value"
  //! lines (semantic: frontends/semantic_store_settings.hpp), checked on resume. It is built
  //! under a temporary name and renamed, so `path` either does not exist or is a complete, empty
  //! store. Throws MapStoreError if `path` exists or cannot be written.
  static MapStore create(const std::string& path, const SystemConfig& config,
                         const std::string& front_end, const std::string& front_end_settings = "");
  //! Opens an existing store, read-only or for resuming. Checks, in this order, that it exists,
  //! is an SQLite database, is a ratslam map store, has a format version this program reads,
  //! passes SQLite's integrity check, and holds a valid configuration whose rows match their
  //! checksums; each failure is a MapStoreError naming the file and the problem. Read-only, it
  //! creates no file beside the store (see docs/map-store.md, "Reading a store").
  static MapStore open(const std::string& path, bool writable);

  MapStore(MapStore&&) = default;
  MapStore& operator=(MapStore&&) = delete;
  //! A store opened for writing is switched back to SQLite's rollback journal when closed, so a
  //! finished store is one file and reading it later creates nothing beside it.
  ~MapStore();

  const std::string& path() const { return db_.path(); }
  int format_version() const { return format_version_; }
  const SystemConfig& config() const { return config_; }
  const std::string& front_end() const { return front_end_; }
  //! The front end's own parameters as stored ("key = value" lines; empty for most front ends).
  const std::string& front_end_settings() const { return front_end_settings_; }
  //! Frames saved so far (0 for a store that was never saved into).
  std::size_t frames() const { return frames_; }

  //! Throws MapStoreError naming the first key whose value differs (or the front end);
  //! `[general] topic_root` (a ROS topic prefix) is not compared.
  void check_same_run(const SystemConfig& config, const std::string& front_end) const;
  //! Throws MapStoreError naming the first front-end setting whose value differs.
  void check_same_front_end_settings(const std::string& front_end_settings) const;

  //! Saves the system after `frames.back()` in one transaction: the frames since the last save
  //! (which must continue it), new view cells (all of them for a front end whose cells change),
  //! every experience (relaxation moves them), new links and objects, and the remaining state.
  //! Nothing is changed when it throws.
  void save(const RatSlamSystem& system, const std::vector<StoredFrame>& frames,
            const SequenceProgress& progress);

  //! The saved state, ready for RatSlamSystem::restore (nullopt: never saved into); throws
  //! MapStoreError for any malformed row or blob, or a row whose checksum does not match its
  //! values (naming the table and row). load_progress and load_frames check the same way.
  std::optional<SystemState> load_state() const;
  //! load_state into `system` (made with config() and front_end()); a state the system rejects
  //! is a MapStoreError naming the reason. A store never saved into leaves `system` as it is.
  void restore(RatSlamSystem& system) const;
  SequenceProgress load_progress() const;
  std::vector<StoredFrame> load_frames() const;

 private:
  MapStore(SqliteDatabase db);
  void read_header();
  [[noreturn]] void fail(const std::string& what) const;

  SqliteDatabase db_;
  bool writable_ = false;
  int format_version_ = 0;
  SystemConfig config_;
  std::string front_end_;
  std::string front_end_settings_;
  std::size_t frames_ = 0;
  std::size_t saved_view_cells_ = 0, saved_links_ = 0, saved_objects_ = 0;
};

}  // namespace ratslam::store
