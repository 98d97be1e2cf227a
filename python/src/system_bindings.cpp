// ratslam.System: one RatSlamSystem fed frame by frame from Python, with its results and its
// experience map as NumPy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>

#include "bindings.hpp"
#include "config/ini_config.hpp"
#include "image_array.hpp"
#include "pipeline/view_cells_factory.hpp"
#include "ratslam/engine/backend.hpp"
#include "registry/frontend_registry.hpp"
#include "slam/system.hpp"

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

class System {
 public:
  System(const SystemConfig& config, const std::string& backend, const std::string& device)
      : system_(config, make_backend(backend, device)) {}
  //! With front end `frontend` and, when sequence > 0, sequence view cells of that length.
  System(SystemConfig config, const std::string& backend, const std::string& device,
         const std::string& frontend, int sequence)
      : system_(make_system(std::move(config), make_backend(backend, device), frontend, sequence)) {
  }

  FrameResult step(const py::array& image, double vtrans, double vrot, double dt, bool rgb) {
    check_finite(vtrans, "vtrans");
    check_finite(vrot, "vrot");
    check_finite(dt, "dt");
    if (dt < 0) throw py::value_error("dt must be >= 0 s, got " + std::to_string(dt));
    const ImageView view = image_view(image);
    if (frames_ > 0 && view.mat.size() != size_)
      throw py::value_error("frame " + std::to_string(frames_) + " is " +
                            std::to_string(view.mat.cols) + "x" + std::to_string(view.mat.rows) +
                            " but earlier frames are " + std::to_string(size_.width) + "x" +
                            std::to_string(size_.height));
    Motion motion;
    motion.vtrans = vtrans;
    motion.vrot = vrot;
    motion.dt = frames_ == 0 ? 0.0 : dt;  // the first frame runs no odometry step
    FrameResult result;
    {
      py::gil_scoped_release release;  // the array is held by `view`
      result = system_.step(view.mat, rgb ? ChannelOrder::kRGB : ChannelOrder::kBGR, motion);
    }
    size_ = view.mat.size();
    ++frames_;
    return result;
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
  std::size_t frames() const { return frames_; }
  std::size_t templates() const { return system_.view_cells().size(); }
  const RatSlamSystem& system() const { return system_; }

 private:
  static RatSlamSystem make_system(SystemConfig config,
                                   std::shared_ptr<engine::ComputeBackend> backend,
                                   const std::string& frontend, int sequence) {
    if (sequence < 0)
      throw py::value_error("sequence must be >= 0, got " + std::to_string(sequence));
    if (sequence > 0) config.sequence.length = sequence;
    config.validate();
    const FrontEndEntry* entry = find_front_end(frontend);
    if (entry && !needs_own_view_cells(*entry, config)) return RatSlamSystem(config, backend);
    return RatSlamSystem(config, make_view_cells(frontend, config, backend), backend);
  }

  RatSlamSystem system_;
  std::size_t frames_ = 0;
  cv::Size size_;
};

}  // namespace

void bind_system(py::module_& m) {
  // Structured dtypes: experiences()["x"], links()["from"], ... (field names as in the C++
  // structs).
  PYBIND11_NUMPY_DTYPE(Experience, id, x, y, th, view_id, time);
  PYBIND11_NUMPY_DTYPE(ExperienceLink, from, to, d, heading_rad, facing_rad, dt);
  py::class_<FrameResult>(m, "FrameResult", "What one frame produced (one row of frames.csv).")
      .def_readonly("frame", &FrameResult::frame, "0-based frame index")
      .def_readonly("time", &FrameResult::time, "s since the first frame (sum of dt)")
      .def_property_readonly(
          "view_id", [](const FrameResult& r) { return r.view.id; },
          "active view cell (template) id")
      .def_property_readonly(
          "is_new", [](const FrameResult& r) { return r.view.is_new; },
          "True when this frame created the view cell")
      .def_property_readonly(
          "matched_frame", [](const FrameResult& r) { return r.view.frame; },
          "sequence view cells: the earlier frame whose place was recognised (-1: none, or the "
          "match is to the frame that made view_id)")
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
          "robot pose in the map frame: (x m, y m, th rad)")
      .def_property_readonly(
          "pose_cells",
          [](const FrameResult& r) {
            return py::make_tuple(r.pose_cells.x, r.pose_cells.y, r.pose_cells.th);
          },
          "best pose-cell position (x, y, th), in cells")
      .def("__repr__", [](const FrameResult& r) {
        return "FrameResult(frame=" + std::to_string(r.frame) +
               ", view_id=" + std::to_string(r.view.id) +
               ", is_new=" + (r.view.is_new ? "True" : "False") +
               ", experience_id=" + std::to_string(r.experience_id) + ", action='" +
               action_name(r.action.type) + "')";
      });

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
           py::arg("sequence") = 0,
           "System(preset='demo') or System(config='config_irat.txt'); backend: 'cpu', "
           "'reference', 'vulkan' or 'auto'; device: Vulkan device index or name part; "
           "frontend: 'raw', 'hsi', 'ft' or 'gist'; sequence: L > 0 for sequence view cells of "
           "length L (the config's [sequence] section gives the rest).")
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
      .def("step", &System::step, py::arg("image"), py::arg("vtrans") = 0.0, py::arg("vrot") = 0.0,
           py::arg("dt") = 0.0, py::kw_only(), py::arg("rgb") = false,
           "Processes one frame: image uint8 (H, W) grey or (H, W, 3) BGR (rgb=True: RGB), "
           "odometry vtrans m/s, vrot rad/s over dt s since the previous frame (ignored on the "
           "first frame). Returns a FrameResult.")
      .def("experiences", &System::experiences,
           "The experience map's nodes: structured array with fields id, x, y (m), th (rad), "
           "view_id, time (s).")
      .def("links", &System::links,
           "The experience map's directed links: structured array with fields from, to, d (m), "
           "heading_rad, facing_rad, dt (s).")
      .def("pose_cell_best", &System::pose_cell_best,
           "The pose-cell activity packet's best pose (x, y, th), in cells.")
      .def_property_readonly("frames", &System::frames, "frames processed")
      .def_property_readonly("templates", &System::templates, "view cells (templates) stored")
      .def_property_readonly(
          "topic_root", [](const System& s) { return s.system().config().topic_root; },
          "the config's [general] topic_root")
      .def_property_readonly(
          "backend", [](const System& s) { return s.system().backend().name(); },
          "the compute backend's name");
}

}  // namespace ratslam::python
