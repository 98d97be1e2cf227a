// The built-in demo input: a synthetic route through a textured scene that passes the same
// places more than once, written as an image folder plus an odometry CSV, so `ratslam demo`
// needs nothing from outside the repository.
#pragma once

#include <string>
#include <vector>

namespace ratslam {

struct DemoRouteParams {
  int laps = 2;                  //!< times the closed loop is driven
  int frames_per_lap = 240;      //!< frames for one lap
  double lap_length_m = 96;      //!< loop perimeter, m (a rounded rectangle)
  double camera_hz = 10.0;       //!< frame rate, Hz
  int image_width = 320;         //!< px
  int image_height = 120;        //!< px
  double pixel_noise = 4.0;      //!< std of additive Gaussian noise per pixel, grey levels
  double odometry_noise = 0.02;  //!< relative std of the speeds written to the CSV
  unsigned seed = 7;             //!< seed of the scene and of every noise draw
};

struct DemoRoute {
  std::string image_dir;         //!< folder with frame_00000.png, ...
  std::string odometry_csv;      //!< time,vtrans,vrot
  std::string ground_truth_csv;  //!< frame,x,y,th,place (place = frame index within its lap)
  std::vector<double> x, y, th;  //!< true pose per frame (m, m, rad)
};

//! Generates the route into `out_dir` (created if missing). Deterministic for given params.
//! Throws std::runtime_error if files cannot be written.
DemoRoute generate_demo_route(const DemoRouteParams& params, const std::string& out_dir);

}  // namespace ratslam
