// ViewCells: the local view cells of a front end. One frame in, one ViewMatch out: either a
// stored view cell is recognised or a new one is created. Front ends (raw SAD here; HSI, Gist,
// semantic later) implement this interface; the pose cells only see the ViewMatch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "slam/experience_map.hpp"
#include "slam/view_match.hpp"
#include "slam/view_template_encoder.hpp"
#include "slam/view_template_matcher.hpp"

namespace ratslam::sequence_matching {
class SequenceIndex;
}

namespace ratslam {

//! The per-frame records of view cells that keep one for every frame they saw (sequence view
//! cells: each frame's descriptor and the template active at it; sequence_state.hpp): frames
//! first, first + 1, ..., a map store appends them as rows. Empty for the other front ends.
struct ViewCellsFrames {
  std::size_t first = 0;                  //!< frame number of the first record
  std::size_t descriptor_bytes = 0;       //!< bytes of one descriptor (host order for floats)
  std::vector<std::uint8_t> descriptors;  //!< size() * descriptor_bytes, frame by frame
  std::vector<int> templates;             //!< the template active at each frame
  std::size_t size() const { return templates.size(); }
};

//! The learned view cells as one byte record per cell, for the map store (host/store). Record i
//! is cell first + i: TemplateViewCells writes the template's 8-bit pixels; GsomViewCells its
//! neuron (gsom_view_cells.hpp says how); SemanticViewCells the template's pixels, with its
//! label descriptor in annotations (semantic_view_cells.hpp says how).
struct ViewCellsState {
  std::string kind;       //!< which front end wrote the records: "templates", "gsom", "semantic"
  std::size_t first = 0;  //!< id of records[0]
  std::vector<std::vector<std::uint8_t>> records;
  //! Empty, or one per record: what the front end keeps beside the cell (semantic: its labels).
  std::vector<std::vector<std::uint8_t>> annotations;
  //! What the front end's decisions depend on beyond its cells, always whole whatever `first`
  //! is (semantic: label vocabulary, label totals, frames seen); empty for the others.
  std::vector<std::uint8_t> front_end;
  //! Per-frame records (ViewCellsFrames); state() gives every frame's, state_since() fewer.
  ViewCellsFrames frames;
};

class ViewCells {
 public:
  virtual ~ViewCells() = default;
  //! Processes one camera frame (8-bit grey or colour in `order`).
  virtual ViewMatch process(const cv::Mat& image, ChannelOrder order) = 0;
  //! As process(), where an index has already chosen the view cells worth comparing (sequence
  //! view cells with `search = indexed`): `candidates` are cell ids, strictly ascending, each <
  //! size(). A front end that restricts_to_candidates() compares the frame with those cells
  //! only, by the same rule as process() (so it decides as process() whenever process()'s best
  //! cell is a candidate); the others ignore them and process() the frame.
  virtual ViewMatch process_among(const cv::Mat& image, ChannelOrder order,
                                  const std::vector<int>& candidates) {
    (void)candidates;
    return process(image, order);
  }
  //! True when process_among() compares with the candidates only (the raw SAD templates, HSI and
  //! FT); false for front ends whose match needs every cell (GSOM adapts its winner over all
  //! neurons, semantic scores every cell's labels, loop candidates look at no image).
  virtual bool restricts_to_candidates() const { return false; }
  //! Number of view cells created so far.
  virtual std::size_t size() const = 0;
  //! How much of the store the scans read so far (front ends without a scan report zeros).
  virtual ViewScanStatistics scan_statistics() const { return {}; }

  //! Matching without learning (`ratslam localise`): the best stored cell, or id -1 when none is
  //! close enough; nothing is created or adapted, and is_new is always false.
  virtual ViewMatch recognise(const cv::Mat& image, ChannelOrder order) = 0;
  //! recognise() where an index has already chosen the cells worth comparing (localising with
  //! `search = indexed`), as process_among() is to process(): a front end that
  //! restricts_to_candidates() compares with those cells only, so a frame costs O(candidates),
  //! not O(size()); the others recognise() the frame.
  virtual ViewMatch recognise_among(const cv::Mat& image, ChannelOrder order,
                                    const std::vector<int>& candidates) {
    (void)candidates;
    return recognise(image, order);
  }
  //! The sequence view cells' retrieval index (`[sequence] search = indexed`), for the map store
  //! to write beside a store and load at a restore (store/retrieval_index_file.hpp): not part
  //! of the state, which rebuilds it. Null for every other view cells.
  virtual sequence_matching::SequenceIndex* retrieval_index() const { return nullptr; }
  //! The records of cells first, ..., size() - 1.
  virtual ViewCellsState state(std::size_t first = 0) const = 0;
  //! True when a cell's record can change after it was made (GSOM adapts its winner), so a store
  //! must rewrite every record rather than append the new ones.
  virtual bool cells_change() const { return false; }
  //! state(first) with the per-frame records (ViewCellsState::frames) of frames first_frame on
  //! only, for a store that appends them; front ends that keep none give state(first).
  virtual ViewCellsState state_since(std::size_t first, std::size_t first_frame) const {
    (void)first_frame;
    return state(first);
  }
  //! Replaces every cell with those of `state` (first must be 0): afterwards the view cells
  //! behave exactly as those that wrote it. Throws std::invalid_argument for another kind or a
  //! record of the wrong size, and then holds no cells.
  virtual void restore(const ViewCellsState& state) = 0;
  //! The frames that follow are not continuous with those before (another traversal or
  //! session): view cells that match sequences of frames start a new sequence there, so that no
  //! sequence spans the boundary. The others have nothing to do.
  virtual void begin_traversal() {}

  //! Objects seen in the last processed frame, placed relative to the camera (experience_id is
  //! left unset): RatSlamSystem attaches them to the experience current after that frame.
  //! Front ends without a detector see none.
  virtual std::vector<MapObject> last_frame_objects() const { return {}; }

  //! For the live view (`--view`) only, never called otherwise: view cell `id` drawn as an 8-bit
  //! image (grey or BGR), or an empty Mat when the front end's cells are not images or `id` is not
  //! a cell (the view then says "no image").
  virtual cv::Mat template_image(int /*id*/) const { return {}; }
  //! For the live view only: `image` as this front end would encode it, drawn like
  //! template_image; changes nothing. Empty when the front end cannot say without side effects.
  virtual cv::Mat frame_template_image(const cv::Mat& /*image*/, ChannelOrder /*order*/) const {
    return {};
  }
};

//! OpenRatSLAM's local view cells: encode, SAD-match against all templates, and create a new
//! template when the best error exceeds vt_match_threshold.
class TemplateViewCells final : public ViewCells {
 public:
  //! backend: where the templates live and the SAD scan runs (null: a cpu backend of its own).
  explicit TemplateViewCells(const ViewTemplateParams& params,
                             std::shared_ptr<engine::ComputeBackend> backend = nullptr);
  ViewMatch process(const cv::Mat& image, ChannelOrder order) override;
  //! The SAD scan over the candidates only (ViewTemplateMatcher::match_among), then process()'s
  //! threshold and novelty rule.
  ViewMatch process_among(const cv::Mat& image, ChannelOrder order,
                          const std::vector<int>& candidates) override;
  bool restricts_to_candidates() const override { return true; }
  std::size_t size() const override { return matcher_.size(); }
  ViewScanStatistics scan_statistics() const override { return matcher_.scan_statistics(); }

  ViewMatch recognise(const cv::Mat& image, ChannelOrder order) override;
  //! The SAD scan over the candidates only, then recognise()'s threshold.
  ViewMatch recognise_among(const cv::Mat& image, ChannelOrder order,
                            const std::vector<int>& candidates) override;
  ViewCellsState state(std::size_t first = 0) const override;
  void restore(const ViewCellsState& state) override;
  //! The template's X x Y 8-bit pixels as a grey image (a copy).
  cv::Mat template_image(int id) const override;
  //! The frame's template (encoded now, as process would) as a grey X x Y image.
  cv::Mat frame_template_image(const cv::Mat& image, ChannelOrder order) const override;

  //! Matching decision on an already encoded template (used by process and by tests).
  ViewMatch process_template(ViewTemplate templ);

  const ViewTemplateMatcher& matcher() const { return matcher_; }

 private:
  //! process()'s rule on the scan's best: recognise it within vt_match_threshold, else learn.
  ViewMatch decide(const TemplateMatch& found, ViewTemplate templ);
  //! recognise()'s rule: the match when close enough, else id -1.
  ViewMatch recognised(const TemplateMatch& found) const;

  ViewTemplateEncoder encoder_;
  ViewTemplateMatcher matcher_;
};

}  // namespace ratslam
