// SIGINT and SIGTERM as a request to end a live run cleanly: the first sets a flag that the live
// frame source reads (it then ends the input, and the run saves its map and writes its outputs as
// at the end of a recorded input); a second one ends the program at once (default action).
#pragma once

namespace ratslam::ros2 {

void install_stop_signals();
bool stop_requested();

}  // namespace ratslam::ros2
