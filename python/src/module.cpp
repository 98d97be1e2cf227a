// `import ratslam`: the RatSLAM system (frames and odometry in, matches, poses and the experience
// map out as NumPy arrays) and `ratslam eval` from Python.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "config/ini_config.hpp"

PYBIND11_MODULE(ratslam, m) {
  m.doc() =
      "RatSLAM: view cells, pose cells and the experience map (C++ engine, Python interface).\n\n"
      "  system = ratslam.System.from_preset('demo')\n"
      "  result = system.step(frame, vtrans=0.5, vrot=0.0, dt=0.1)\n"
      "  system.experiences['x'], system.links['heading'], system.pose_cell_best\n"
      "  system.save('map.db'); later = ratslam.System.load('map.db')\n"
      "  later.localise(frame, vtrans=0.5, dt=0.1).experience_id\n"
      "  summary = ratslam.evaluate(images=[...], ground_truth='gt.csv', out_dir='out')\n\n"
      "Names: a value that is a column of one of ratslam's output files has that column's name "
      "(experiences.csv: id, x, y, th, template_id, time; links.csv: from, to, d, heading, "
      "facing, dt; frames.csv and localisation.csv: template_id, template_new, match_error, "
      "...; the map store's sessions table); a tuple of the columns x, y, th is named after "
      "them (map_pose: map_x, map_y, map_th; pose_cells: pc_x, pc_y, pc_th). Angles are in "
      "radians, distances in metres, times in seconds. Reading the system's state is a "
      "property (frames, templates, experiences, links, pose_cell_best, sessions); doing "
      "something is a method (step, localise, save, load). FrameResult.view_id and is_new, "
      "the names before this rule, still work.";
  m.attr("__version__") = RATSLAM_VERSION;
  m.attr("__license__") = "GPL-3.0-or-later";  // LICENSE; FFTW (GPL-2+) and the GPL-3 presets
  m.def("presets", &ratslam::preset_names, "Names of the built-in parameter sets.");
  ratslam::python::bind_errors(m);
  ratslam::python::bind_system(m);
  ratslam::python::bind_evaluation(m);
  ratslam::python::bind_tune(m);
}
