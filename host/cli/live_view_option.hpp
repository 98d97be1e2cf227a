// --view, shared by `run` and `localise`: the live view window (host/live_view/).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>

#include "live_view/live_view_sink.hpp"
#include "live_view/live_view_window.hpp"
#include "pipeline/frame_sink.hpp"

namespace ratslam::cli {

inline void add_live_view_option(CLI::App* command, bool& view) {
  command->add_flag("--view", view,
                    "show the run live in a window (needs an X display): the frame, its and the "
                    "matched view template, the pose-cell activity, the experience map; redrawn "
                    "at most 10 times a second");
}

//! What RunOptions / LocaliseOptions::make_live_view get: empty without --view.
inline std::function<std::unique_ptr<FrameSink>()> live_view_factory(bool view,
                                                                     const std::string& title) {
  if (!view) return {};
  return [title] {
    return std::make_unique<live_view::LiveViewSink>(
        std::make_unique<live_view::LiveViewWindow>(title));
  };
}

}  // namespace ratslam::cli
