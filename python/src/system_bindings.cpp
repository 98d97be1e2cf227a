// ratslam.System: one RatSlamSystem fed frame by frame from Python, with its results and its
// experience map as NumPy arrays, saved to and loaded from a map store. Names follow the rule in
// the module docstring (module.cpp): a value that is a column of an output file has that
// column's name; reading state is a property, doing something a method.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "config/ini_config.hpp"
#include "image_array.hpp"
#include "pipeline/view_cells_factory.hpp"
#include "ratslam/engine/backend.hpp"
#include "registry/frontend_registry.hpp"
#include "slam/system.hpp"
#include "store/map_store.hpp"

namespace ratslam::python {
namespace py = pybind11;
namespace {

const char* action_name(ExperienceActionType type) {
  switch (type) {
    case ExperienceActionType::kNone:
      return "none";
    case ExperienceActionType::kCreateNode:
      return "create_node";
    case ExperienceActionType::kCreateEdge:
      return "create_edge";
    case ExperienceActionType::kSetNode:
      return "set_node";
  }
  return "unknown";
}

void check_finite(double value, const char* name) {
  if (!std::isfinite(value))
    throw py::value_error(std::string(name) + " must be finite, got " + std::to_string(value));
}

std::shared_ptr<engine::ComputeBackend> make_backend(const std::string& backend,
                                                     const std::string& device) {
  engine::BackendOptions options;
  options.vulkan_device = device;
  return engine::create_backend(engine::parse_backend_kind(backend), options);
}

// The front ends the Python module builds: those whose view cells need only the configuration.
std::vector<std::string> python_front_ends() {
  return front_end_names(
      [](const FrontEndEntry& e) { return e.config_only && bool(e.make_view_cells); });
}

std::string quoted_front_ends(const std::string& last) {
  std::vector<std::string> names = python_front_ends();
  for (std::string& n : names) n = "'" + n + "'";
  return join_front_end_names(names, last);
}

// A frame's image, checked against the size of the frames before it (`size` empty: none yet).
ImageView checked_image(const py::array& image, std::size_t frame, const cv::Size& size) {
  ImageView view = image_view(image);
  if (!size.empty() && view.mat.size() != size)
    throw py::value_error("frame " + std::to_string(frame) + " is " +
                          std::to_string(view.mat.cols) + "x" + std::to_string(view.mat.rows) +
                          " but earlier frames are " + std::to_string(size.width) + "x" +
                          std::to_string(size.height));
  return view;
}

Motion checked_motion(double vtrans, double vrot, double dt, bool first) {
  check_finite(vtrans, "vtrans");
  check_finite(vrot, "vrot");
  check_finite(dt, "dt");
  if (dt < 0) throw py::value_error("dt must be >= 0 s, got " + std::to_string(dt));
  Motion motion;
  motion.vtrans = vtrans;
  motion.vrot = vrot;
  motion.dt = first ? 0.0 : dt;  // a sequence's first frame runs no odometry step
  return motion;
}

class System {
 public:
  System(const SystemConfig& config, const std::string& backend, const std::string& device)
      : config_(config), system_(config, make_backend(backend, device)) {}
  //! With front end `frontend` and, when sequence > 0, sequence view cells of that length.
  System(SystemConfig config, const std::string& backend, const std::string& device,
         const std::string& frontend, int sequence)
      : config_(with_sequence(std::move(config), sequence)),
        system_(make_system(config_, make_backend(backend, device), frontend)),
        front_end_(frontend) {}

  //! The system saved in the map store at `path`; its next step begins a new session.
  static std::unique_ptr<System> load(const std::string& path, const std::string& backend,
                                      const std::string& device) {
    const store::MapStore store = store::MapStore::open(path, false);
    const FrontEndEntry* entry = find_front_end(store.front_end());
    const std::vector<std::string> offered = python_front_ends();
    if (!entry || std::find(offered.begin(), offered.end(), entry->name) == offered.end())
      throw py::value_error(path + ": made with front end '" + store.front_end() +
                            "', which the Python module does not build (it builds " +
                            quoted_front_ends(" and ") + ")");
    auto system = std::make_unique<System>(store.config(), backend, device, store.front_end(), 0);
    store.restore(system->system_);
    system->frames_ = store.load_frames();
    system->sessions_ = store.sessions();
    const store::SequenceProgress progress = store.load_progress();
    system->size_ = cv::Size(progress.image_width, progress.image_height);
    return system;
  }

  FrameResult step(const py::array& image, double vtrans, double vrot, double dt, bool rgb) {
    const ImageView view = checked_image(image, system_.frames(), size_);
    const Motion motion = checked_motion(vtrans, vrot, dt, !session_open_);
    if (!session_open_) {
      // A loaded map: the frames from here are a new session, starting at no known place.
      if (system_.frames() > 0) system_.begin_session();
      const int number = sessions_.empty() ? 1 : sessions_.back().number + 1;
      sessions_.push_back({number, system_.frames(), 0, "python", store::utc_timestamp_now()});
      session_open_ = true;
    }
    FrameResult result;
    {
      py::gil_scoped_release release;  // the array is held by `view`
      result = system_.step(view.mat, rgb ? ChannelOrder::kRGB : ChannelOrder::kBGR, motion);
    }
    size_ = view.mat.size();
    frames_.push_back({result, "", sessions_.back().number});
    ++sessions_.back().frames;
    return result;
  }

  //! Matches a frame against the map without learning (as `ratslam localise`).
  LocalisationResult localise(const py::array& image, double vtrans, double vrot, double dt,
                              bool rgb) {
    const ImageView view = checked_image(image, localised_, size_);
    const Motion motion = checked_motion(vtrans, vrot, dt, localised_ == 0);
    LocalisationResult result;
    {
      py::gil_scoped_release release;
      result = system_.localise(view.mat, rgb ? ChannelOrder::kRGB : ChannelOrder::kBGR, motion,
                                localised_);
    }
    localise_time_ += motion.dt;
    result.time = localise_time_;
    ++localised_;
    if (size_.empty()) size_ = view.mat.size();
    return result;
  }

  //! A new map store at `path` (which must not exist) holding the system and every frame.
  void save(const std::string& path) const {
    if (frames_.empty()) throw py::value_error("nothing to save: no frame has been stepped");
    store::MapStore store = store::MapStore::create(path, config_, front_end_);
    for (const store::MapSession& s : sessions_)
      if (s.frames > 0) store.begin_session(s.input, s.started, s.first_frame);
    store::SequenceProgress progress;
    progress.image_width = size_.width;
    progress.image_height = size_.height;
    store.save(system_, frames_, progress);
  }

  py::array_t<Experience> experiences() const {
    const auto& e = system_.experience_map().experiences();
    return py::array_t<Experience>(static_cast<py::ssize_t>(e.size()), e.data());
  }
  py::array_t<ExperienceLink> links() const {
    const auto& l = system_.experience_map().links();
    return py::array_t<ExperienceLink>(static_cast<py::ssize_t>(l.size()), l.data());
  }
  py::tuple pose_cell_best() const {
    const PoseCellPose& p = system_.pose_cells().best();
    return py::make_tuple(p.x, p.y, p.th);
  }
  py::list sessions() const {
    py::list list;
    for (const store::MapSession& s : sessions_) {
      if (s.frames == 0) continue;
      py::dict d;
      d["session"] = s.number;
      d["first_frame"] = s.first_frame;
      d["frames"] = s.frames;
      d["input"] = s.input;
      d["started"] = s.started;
      list.append(d);
    }
    return list;
  }
  std::size_t frames() const { return system_.frames(); }
  std::size_t templates() const { return system_.view_cells().size(); }
  const RatSlamSystem& system() const { return system_; }
  const std::string& front_end() const { return front_end_; }

 private:
  static SystemConfig with_sequence(SystemConfig config, int sequence) {
    if (sequence < 0)
      throw py::value_error("sequence must be >= 0, got " + std::to_string(sequence));
    if (sequence > 0) config.sequence.length = sequence;
    config.validate();
    return config;
  }
  static RatSlamSystem make_system(const SystemConfig& config,
                                   std::shared_ptr<engine::ComputeBackend> backend,
                                   const std::string& frontend) {
    const FrontEndEntry* entry = find_front_end(frontend);
    if (entry && !needs_own_view_cells(*entry, config)) return RatSlamSystem(config, backend);
    return RatSlamSystem(config, make_view_cells(frontend, config, backend), backend);
  }

  SystemConfig config_;
  RatSlamSystem system_;
  std::string front_end_ = "raw";
  std::vector<store::StoredFrame> frames_;   //!< every frame stepped (loaded ones included)
  std::vector<store::MapSession> sessions_;  //!< loaded ones, then this one once stepped
  bool session_open_ = false;                //!< a frame was stepped since construction/load
  cv::Size size_;                            //!< the frames' size (empty: none yet)
  std::size_t localised_ = 0;                //!< frames localised
  double localise_time_ = 0.0;               //!< s, summed over the localised frames
};

}  // namespace

void bind_system(py::module_& m) {
  // Structured dtypes with the columns of experiences.csv and links.csv (the C++ fields are
  // view_id, heading_rad and facing_rad: slam/experience_map.hpp).
  PYBIND11_NUMPY_DTYPE_EX(Experience, id, "id", x, "x", y, "y", th, "th", view_id, "template_id",
                          time, "time");
  PYBIND11_NUMPY_DTYPE_EX(ExperienceLink, from, "from", to, "to", d, "d", heading_rad, "heading",
                          facing_rad, "facing", dt, "dt");
  py::class_<FrameResult>(m, "FrameResult",
                          "What one frame produced: one row of frames.csv, with its names.")
      .def_readonly("frame", &FrameResult::frame, "0-based frame index (over all sessions)")
      .def_readonly("time", &FrameResult::time, "s since the map's first frame (sum of dt)")
      .def_property_readonly(
          "template_id", [](const FrameResult& r) { return r.view.id; },
          "active view cell (template) id")
      .def_property_readonly(
          "template_new", [](const FrameResult& r) { return r.view.is_new; },
          "True when this frame created the view cell")
      .def_property_readonly(
          "view_id", [](const FrameResult& r) { return r.view.id; }, "the old name of template_id")
      .def_property_readonly(
          "is_new", [](const FrameResult& r) { return r.view.is_new; },
          "the old name of template_new")
      .def_property_readonly(
          "matched_frame", [](const FrameResult& r) { return r.view.frame; },
          "sequence view cells: the earlier frame whose place was recognised (-1: none, or the "
          "match is to the frame that made template_id)")
      .def_property_readonly(
          "match_error", [](const FrameResult& r) { return r.view.error; },
          "best match error (mean |diff|; inf when nothing was compared)")
      .def_readonly("experience_id", &FrameResult::experience_id,
                    "current experience after the frame")
      .def_property_readonly(
          "action", [](const FrameResult& r) { return action_name(r.action.type); },
          "'none', 'create_node', 'create_edge' (loop closure) or 'set_node'")
      .def_property_readonly(
          "action_src", [](const FrameResult& r) { return r.action.src_id; },
          "experience current before the action (-1 if none)")
      .def_property_readonly(
          "action_dest", [](const FrameResult& r) { return r.action.dest_id; },
          "experience created or switched to (-1 if none)")
      .def_property_readonly(
          "map_pose",
          [](const FrameResult& r) { return py::make_tuple(r.map_x, r.map_y, r.map_th); },
          "robot pose in the map frame (map_x m, map_y m, map_th rad)")
      .def_property_readonly(
          "pose_cells",
          [](const FrameResult& r) {
            return py::make_tuple(r.pose_cells.x, r.pose_cells.y, r.pose_cells.th);
          },
          "best pose-cell position (pc_x, pc_y, pc_th), in cells")
      .def("__repr__", [](const FrameResult& r) {
        return "FrameResult(frame=" + std::to_string(r.frame) +
               ", template_id=" + std::to_string(r.view.id) +
               ", template_new=" + (r.view.is_new ? "True" : "False") +
               ", experience_id=" + std::to_string(r.experience_id) + ", action='" +
               action_name(r.action.type) + "')";
      });

  py::class_<LocalisationResult>(
      m, "LocalisationResult",
      "What one frame of System.localise found: one row of localisation.csv, with its names.")
      .def_readonly("frame", &LocalisationResult::frame, "0-based index of the localised frame")
      .def_readonly("time", &LocalisationResult::time, "s since the first localised frame")
      .def_property_readonly(
          "template_id", [](const LocalisationResult& r) { return r.view.id; },
          "the recognised view cell (-1: none within the match threshold)")
      .def_property_readonly(
          "match_error", [](const LocalisationResult& r) { return r.view.error; },
          "its match error (inf when nothing was recognised)")
      .def_readonly("experience_id", &LocalisationResult::experience_id,
                    "the recognised view's experience nearest the pose-cell packet (-1: none)")
      .def_readonly("pose_cell_distance", &LocalisationResult::pose_cell_distance,
                    "pose-cell distance to that experience, cells (inf: none)")
      .def_property_readonly(
          "pose_cells",
          [](const LocalisationResult& r) {
            return py::make_tuple(r.pose_cells.x, r.pose_cells.y, r.pose_cells.th);
          },
          "best pose-cell position (pc_x, pc_y, pc_th), in cells")
      .def_property_readonly(
          "map_pose",
          [](const LocalisationResult& r) { return py::make_tuple(r.map_x, r.map_y, r.map_th); },
          "that experience's map pose (map_x m, map_y m, map_th rad)")
      .def("__repr__", [](const LocalisationResult& r) {
        return "LocalisationResult(frame=" + std::to_string(r.frame) +
               ", template_id=" + std::to_string(r.view.id) +
               ", experience_id=" + std::to_string(r.experience_id) + ")";
      });

  // pybind11 copies docstrings, but these are kept for the module's life anyway.
  static const std::string init_doc =
      "System(preset='demo') or System(config='config_irat.txt'); backend: 'cpu', "
      "'reference', 'vulkan' or 'auto'; device: Vulkan device index or name part; "
      "frontend: " +
      quoted_front_ends(" or ") +
      "; sequence: L > 0 for sequence view cells of length L (the config's [sequence] section "
      "gives the rest).";
  static const std::string load_doc =
      "System.load(path, backend='cpu', device=''): the system saved in the map store at path "
      "(by System.save or `ratslam run --map`), front ends " +
      quoted_front_ends(" and ") +
      ". Its frames, experiences and sessions are the store's; the next step begins a new "
      "session (input 'python'), which starts at no known place and joins the map where it "
      "recognises a stored one (as `ratslam run --extend`). Raises MapStoreError naming the "
      "file and the problem.";
  static const std::string step_doc =
      "Processes one frame: image uint8 (H, W) grey or (H, W, 3) BGR (rgb=True: RGB), "
      "odometry vtrans m/s, vrot rad/s over dt s since the previous frame (ignored on a "
      "session's first frame). Frames must keep the map's image size. Returns a FrameResult.";

  py::class_<System>(m, "System",
                     "The RatSLAM system: feed it frames with their odometry, one at a time.")
      .def(py::init([](const std::string& preset, const std::string& config,
                       const std::string& backend, const std::string& device,
                       const std::string& frontend, int sequence) {
             if (preset.empty() == config.empty())
               throw py::value_error("give exactly one of preset= or config=");
             return std::make_unique<System>(
                 config.empty() ? preset_config(preset) : load_ini_config(config), backend, device,
                 frontend, sequence);
           }),
           py::kw_only(), py::arg("preset") = "", py::arg("config") = "",
           py::arg("backend") = "cpu", py::arg("device") = "", py::arg("frontend") = "raw",
           py::arg("sequence") = 0, init_doc.c_str())
      .def_static(
          "from_preset",
          [](const std::string& name, const std::string& backend) {
            return std::make_unique<System>(preset_config(name), backend, "");
          },
          py::arg("name"), py::arg("backend") = "cpu",
          "A system with a built-in parameter set (ratslam.presets()).")
      .def_static(
          "from_config",
          [](const std::string& path, const std::string& backend) {
            return std::make_unique<System>(load_ini_config(path), backend, "");
          },
          py::arg("path"), py::arg("backend") = "cpu",
          "A system with an OpenRatSLAM INI config file (raises ConfigError, a ValueError, "
          "naming the file, line and key of a bad entry).")
      .def_static("load", &System::load, py::arg("path"), py::arg("backend") = "cpu",
                  py::arg("device") = "", load_doc.c_str())
      .def("step", &System::step, py::arg("image"), py::arg("vtrans") = 0.0, py::arg("vrot") = 0.0,
           py::arg("dt") = 0.0, py::kw_only(), py::arg("rgb") = false, step_doc.c_str())
      .def("localise", &System::localise, py::arg("image"), py::arg("vtrans") = 0.0,
           py::arg("vrot") = 0.0, py::arg("dt") = 0.0, py::kw_only(), py::arg("rgb") = false,
           "Localises one frame in the map without learning (as `ratslam localise`): the view "
           "cells only recognise, a recognised view moves the pose cells, which integrate the "
           "odometry (dt ignored on the first localised frame); no view cell, experience or link "
           "is made. Returns a LocalisationResult.")
      .def("save", &System::save, py::arg("path"),
           "Saves the system and every frame into a new map store at path (docs/map-store.md), "
           "which `ratslam localise`, `ratslam run --map ... --extend` and System.load read. "
           "Raises MapStoreError if path exists or cannot be written, ValueError before any "
           "frame.")
      .def_property_readonly("experiences", &System::experiences,
                             "The experience map's nodes: structured array with the columns of "
                             "experiences.csv: id, x, y (m), th (rad), template_id, time (s).")
      .def_property_readonly("links", &System::links,
                             "The experience map's directed links: structured array with the "
                             "columns of links.csv: from, to, d (m), heading (rad), facing (rad), "
                             "dt (s).")
      .def_property_readonly("pose_cell_best", &System::pose_cell_best,
                             "The pose-cell activity packet's best pose (x, y, th), in cells.")
      .def_property_readonly("sessions", &System::sessions,
                             "The map's sessions, as the store's sessions table: a list of dicts "
                             "with session, first_frame, frames, input, started.")
      .def_property_readonly("frames", &System::frames, "frames stepped (over all sessions)")
      .def_property_readonly("templates", &System::templates, "view cells (templates) stored")
      .def_property_readonly("frontend", &System::front_end, "the front end's name")
      .def_property_readonly(
          "topic_root", [](const System& s) { return s.system().config().topic_root; },
          "the config's [general] topic_root")
      .def_property_readonly(
          "backend", [](const System& s) { return s.system().backend().name(); },
          "the compute backend's name");
}

}  // namespace ratslam::python
