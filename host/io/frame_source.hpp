// FrameSource: where camera frames come from (a list of image folders, a video file, or an
// image-list file). First stage of the per-frame flow.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "slam/motion.hpp"

namespace ratslam {

//! Thrown for a missing folder or file, an empty source, or an unreadable image; what() names
//! the path.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Frame {
  cv::Mat image;            //!< 8-bit BGR (or grey) as decoded by OpenCV
  std::size_t index;        //!< 0-based position in the stream
  std::string name;         //!< file path, or "video:N"
  std::size_t segment = 0;  //!< which folder of a multi-folder stream (a traversal); else 0
};

//! Motion that arrives with the frames (a bag's odometry topic), as opposed to an odometry
//! file beside the images or visual odometry on them.
class FrameOdometry {
 public:
  virtual ~FrameOdometry() = default;
  //! The Motion of the frame last returned by FrameSource::next() (dt = 0 for the first frame).
  virtual const Motion& motion() const = 0;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  //! Next frame; false at the end. Throws InputError if an image cannot be decoded.
  virtual bool next(Frame& frame) = 0;
  //! Number of frames, when known in advance (image lists); -1 for a video.
  virtual long long size() const = 0;
  //! The source's own odometry, valid while the source lives; null when it brings none.
  virtual const FrameOdometry* odometry() const { return nullptr; }
  //! A line for the log once the input has been read (what was read, what was skipped); empty:
  //! nothing to add.
  virtual std::string report() const { return {}; }
  //! A live input (ROS 2 topics): frames arrive as they are made, so a resumed run cannot read
  //! the frames it already holds again; it numbers the new ones on from the store's instead.
  virtual bool live() const { return false; }
  //! A live input's first frame gets this index (a resumed run's saved frame count).
  virtual void number_from(std::size_t /*first_index*/) {}
  //! A live input's counts for summary.json ("dropped_frames", ...); empty for recorded input.
  virtual std::map<std::string, std::size_t> live_counts() const { return {}; }
};

//! Name order with digit runs compared as numbers ("2.jpg" < "10.jpg"; "Image009" < "Image010";
//! the same value with fewer leading zeros first: "1" < "01"); the order datasets number their
//! frames in.
bool natural_less(const std::string& a, const std::string& b);

//! The images of one folder (full paths) in natural_less order of their file names. Throws
//! InputError if the folder is missing, not a folder, or holds no images.
std::vector<std::string> list_image_folder(const std::string& folder);
//! Decodes one image the way every frame source does: 8-bit, grey stays one channel, colour is
//! BGR. Throws InputError naming the file if it cannot be read or decoded.
cv::Mat read_image(const std::string& path);

//! Images of several folders as one stream, folder by folder in the given order, each folder's
//! files sorted by name (natural_less) (extensions: png jpg jpeg bmp tif tiff ppm pgm,
//! case-insensitive). Throws InputError if a folder is missing or holds no images.
std::unique_ptr<FrameSource> open_image_folders(const std::vector<std::string>& folders);
//! A text file with one image path per line (relative paths are relative to the file's folder;
//! blank lines and lines starting with # are skipped).
std::unique_ptr<FrameSource> open_image_list(const std::string& list_file);
//! A video file read with OpenCV's VideoCapture. Throws InputError if it cannot be opened.
std::unique_ptr<FrameSource> open_video(const std::string& path);

}  // namespace ratslam
