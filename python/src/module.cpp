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
      "  system.experiences()['x'], system.links(), system.pose_cell_best()\n"
      "  summary = ratslam.evaluate(images=[...], ground_truth='gt.csv', out_dir='out')";
  m.attr("__version__") = RATSLAM_VERSION;
  m.attr("__license__") = "GPL-3.0-or-later";  // LICENSE; FFTW (GPL-2+) and the GPL-3 presets
  m.def("presets", &ratslam::preset_names, "Names of the built-in parameter sets.");
  ratslam::python::bind_errors(m);
  ratslam::python::bind_system(m);
  ratslam::python::bind_evaluation(m);
}
