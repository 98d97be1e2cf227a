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
#include "store/row_fingerprints.hpp"

namespace ratslam::store {

//! The map-store format this program writes. Raise it with any change to the schema or to a
//! blob's layout. Version 2 added a checksum to every row and the semantic front end; version 3
//! the `sessions` table; version 4 the `pose_cell_views` and `sequence_frames` tables (rows that
//! a save appends or rewrites one by one, where version 3 rewrote two growing blobs). Version-2
//! stores are read as one session; version-2 and -3 stores become version 4 with their first
//! save (which adds the tables); version-1 stores are refused naming their version
//! (docs/map-store.md).
constexpr int kMapStoreFormatVersion = 4;
//! The oldest format this program reads.
constexpr int kOldestReadableMapStoreFormatVersion = 2;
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
  int session = 0;   //!< load_frames: the session it belongs to (1, 2, ...); ignored by save
};

//! One session of a map: a run, or a later run that extended the map (`ratslam run --extend`).
//! Its frames are first_frame .. first_frame + frames - 1; session n + 1 starts right after n.
struct MapSession {
  int number = 1;               //!< 1, 2, ...
  std::size_t first_frame = 0;  //!< the store's frame number of its first frame
  std::size_t frames = 0;       //!< frames saved in it so far
  std::string input;            //!< what it ran on ("images route/images"); "" before version 3
  std::string started;          //!< UTC start, ISO 8601 ("2026-12-17T14:19:20Z"); "" likewise
};

//! Now as MapSession::started writes it (UTC, ISO 8601, whole seconds).
std::string utc_timestamp_now();

//! The rows one save wrote, per table (what it cost: docs/map-store.md, "Saving").
struct SaveRows {
  std::size_t frames = 0, view_cells = 0, sequence_frames = 0;
  std::size_t experiences = 0, pose_cell_views = 0;  //!< those whose values changed
  std::size_t links = 0;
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
  //! The sessions, in order: as saved, plus one begun and not saved into yet. A version-2 store
  //! holds one session covering its frames (input and start unknown: ""); a store never saved
  //! into holds none.
  const std::vector<MapSession>& sessions() const { return sessions_; }
  //! A new session (number: the last one's + 1) from frame `first_frame` on (default: the next
  //! frame to be saved; a store that holds the frames of several sessions at once, as the
  //! Python module's save, gives each). A store whose last session is continued (`--resume`)
  //! needs no call; a save into a store without a session begins one with an empty input. A
  //! session begun at the frame the last one begins at replaces it (it holds no frames yet).
  //! Writes nothing: the session's row comes with the next save. Throws MapStoreError for a
  //! first frame already saved or before the last session's.
  void begin_session(const std::string& input, const std::string& started,
                     std::optional<std::size_t> first_frame = std::nullopt);

  //! Throws MapStoreError naming the first key whose value differs (or the front end);
  //! `[general] topic_root` (a ROS topic prefix) and `[sequence] index_localise_scan` (what
  //! localisation compares with) are not compared.
  void check_same_run(const SystemConfig& config, const std::string& front_end) const;
  //! Throws MapStoreError naming the first front-end setting whose value differs.
  void check_same_front_end_settings(const std::string& front_end_settings) const;
  //! Throws MapStoreError unless the store's last saved frame was width x height pixels (a
  //! session that extends the map must see the same images: the templates and the visual
  //! odometry are cut from pixel positions). A store never saved into accepts any size.
  void check_same_image_size(int width, int height) const;

  //! Saves the system after `frames.back()` in one transaction: the frames since the last save
  //! (which must continue it), new view cells (all of them for a front end whose cells change),
  //! the sequence view cells' frames since the last save, the experiences and pose-cell views
  //! whose values changed since the last save of this MapStore (all of them at its first save),
  //! new links and objects, the sessions and the remaining state. The first save switches the
  //! store to WAL mode and turns a version-2 or -3 store into version 4 (adds the tables), so a
  //! store opened for writing but never saved into is left as it was. Nothing is changed when
  //! it throws.
  void save(const RatSlamSystem& system, const std::vector<StoredFrame>& frames,
            const SequenceProgress& progress);
  //! The rows the last save wrote.
  const SaveRows& last_save_rows() const { return last_save_rows_; }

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
  void read_sessions();
  void upgrade_format();
  [[noreturn]] void fail(const std::string& what) const;

  SqliteDatabase db_;
  bool writable_ = false;
  int format_version_ = 0;
  SystemConfig config_;
  std::string front_end_;
  std::string front_end_settings_;
  std::size_t frames_ = 0;
  std::size_t saved_view_cells_ = 0, saved_links_ = 0, saved_objects_ = 0;
  std::size_t saved_sequence_frames_ = 0;
  RowFingerprints experience_prints_, view_prints_;  // rows as this MapStore last saved them
  SaveRows last_save_rows_;
  std::vector<MapSession> sessions_;
  bool saved_since_open_ = false;  //!< a save switched the store to WAL mode
};

}  // namespace ratslam::store
