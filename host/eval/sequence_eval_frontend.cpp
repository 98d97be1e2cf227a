// Sequence view cells under evaluation: one search per frame, replays per uniqueness threshold.
#include "eval/sequence_eval_frontend.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

#include "frontends/gsom_view_cells.hpp"
#include "frontends/preprocessed_view_cells.hpp"

namespace ratslam::eval {
namespace {

using sequence_matching::SequenceDecision;

class SequenceEvalFrontEnd final : public EvalFrontEnd {
 public:
  SequenceEvalFrontEnd(const std::string& frontend, std::unique_ptr<EvalFrontEnd> inner,
                       EncoderMaker make_encoder, const SystemConfig& config)
      : frontend_(frontend),
        make_encoder_(std::move(make_encoder)),
        config_(config),
        inner_(std::move(inner)),
        backend_(engine::create_backend(engine::BackendKind::kCpu)) {
    config_.sequence.validate();
    if (!config_.sequence.enabled())
      throw std::invalid_argument("sequence evaluation: sequence.length must be > 0");
    // The online view cells themselves do the search, so replay and the full run cannot differ:
    // a frame-level probe whose inner front end is never asked (it recognises nothing itself).
    probe_ = std::make_unique<sequence_matching::SequenceViewCells>(
        std::make_unique<NeverRecognises>(), make_encoder_(config_), config_.sequence, backend_);
    probe_->keep_scores(true);
  }

  std::string name() const override { return frontend_ + "_seq" + std::to_string(length()); }

  void add_frame(const cv::Mat& image) override {
    inner_->add_frame(image);
    probe_->process(image, ChannelOrder::kBGR);
    decisions_.push_back(probe_->last_decision());
    last_scores_ = probe_->last_scores();
    last_scores_.resize(decisions_.size() - 1, std::numeric_limits<float>::infinity());
  }

  void begin_traversal() override {
    inner_->begin_traversal();
    probe_->begin_traversal();
    traversal_starts_.push_back(decisions_.size());
  }

  std::vector<ViewMatch> replay(double threshold, const std::vector<bool>* skip) const override {
    if (skip) throw std::logic_error("sequence evaluation cannot be nested");
    std::vector<bool> decided(decisions_.size());
    for (std::size_t k = 0; k < decisions_.size(); ++k)
      decided[k] = decisions_[k].recognised_at(threshold);
    return replay_decided(decided);
  }

  // The full run's view cells hand a recognised match on only as unique as the map's threshold
  // for it (SequenceViewCells::hands_over: another for a frame of an earlier traversal).
  std::vector<ViewMatch> replay_handed_over(double threshold) const override {
    std::vector<bool> handed(decisions_.size());
    std::size_t start = 0, next = 0;  // the current traversal's first frame
    for (std::size_t k = 0; k < decisions_.size(); ++k) {
      for (; next < traversal_starts_.size() && traversal_starts_[next] <= k; ++next)
        start = traversal_starts_[next];
      handed[k] = decisions_[k].handed_over_at(threshold, start, config_.sequence);
    }
    return replay_decided(handed);
  }

  std::unique_ptr<ViewCells> make_view_cells(const SystemConfig& config,
                                             double threshold) const override {
    SystemConfig c = config;
    c.sequence.uniqueness_threshold = threshold;
    return std::make_unique<sequence_matching::SequenceViewCells>(
        inner_->make_view_cells(config, inner_->configured_threshold()), make_encoder_(c),
        c.sequence, backend_);
  }

  double configured_threshold() const override { return config_.sequence.uniqueness_threshold; }

  // The sequence score of every end (the sum of the L enhanced differences along its best line,
  // lower is better) over the ends the search looks at (older than exclude_recent); frames before
  // the L-th, or with too few stored frames for the enhancement window, rank nothing.
  bool ranks() const override { return true; }
  std::vector<float> last_frame_distances() const override { return last_scores_; }

 private:
  // The matches of a replay whose sequence decided the frames k with decided[k]: those name the
  // matched frame's template, the others are the inner front end's replay.
  std::vector<ViewMatch> replay_decided(const std::vector<bool>& decided) const {
    std::vector<ViewMatch> matches = inner_->replay(inner_->configured_threshold(), &decided);
    const sequence_matching::SequenceParams& p = config_.sequence;
    std::vector<long long> last_active;  // as SequenceViewCells keeps it
    for (std::size_t k = 0; k < matches.size(); ++k) {
      if (decided[k]) {
        const auto j = static_cast<std::size_t>(decisions_[k].end);
        ViewMatch m;
        m.id = matches[j].id;  // the template active at frame j (j < k: already final)
        m.frame = decisions_[k].end;
        m.sequence = true;
        m.sequence_uniqueness = decisions_[k].uniqueness;
        m.error = decisions_[k].score;
        matches[k] = m;
      } else if (!p.single_frame_loops && !matches[k].is_new && k > 0 &&
                 sequence_matching::closes_loop(last_active, matches[k].id, k, p.exclude_recent)) {
        matches[k].id = matches[k - 1].id;  // held back: stays at the previous frame's place
        matches[k].frame = static_cast<long long>(k) - 1;
      }
      const auto id = static_cast<std::size_t>(matches[k].id);
      if (id >= last_active.size()) last_active.resize(id + 1, -1);
      last_active[id] = static_cast<long long>(k);
    }
    return matches;
  }

  // The probe's stand-in for the front end: every frame the sequence does not decide is "new".
  class NeverRecognises final : public ViewCells {
   public:
    ViewMatch process(const cv::Mat&, ChannelOrder) override {
      ViewMatch m;
      m.id = static_cast<int>(count_++);
      m.is_new = true;
      return m;
    }
    std::size_t size() const override { return count_; }
    ViewMatch recognise(const cv::Mat&, ChannelOrder) override { return {}; }
    ViewCellsState state(std::size_t) const override { return {}; }
    void restore(const ViewCellsState&) override { count_ = 0; }

   private:
    std::size_t count_ = 0;
  };

  int length() const { return config_.sequence.length; }

  std::string frontend_;
  EncoderMaker make_encoder_;
  SystemConfig config_;
  std::unique_ptr<EvalFrontEnd> inner_;
  std::shared_ptr<engine::ComputeBackend> backend_;
  std::unique_ptr<sequence_matching::SequenceViewCells> probe_;
  std::vector<SequenceDecision> decisions_;
  std::vector<std::size_t> traversal_starts_;  // the frames that began a traversal
  std::vector<float> last_scores_;             // the newest frame's score per end
};

}  // namespace

std::unique_ptr<EvalFrontEnd> make_sequence_eval_frontend(const std::string& frontend,
                                                          std::unique_ptr<EvalFrontEnd> inner,
                                                          EncoderMaker make_encoder,
                                                          const SystemConfig& config) {
  return std::make_unique<SequenceEvalFrontEnd>(frontend, std::move(inner), std::move(make_encoder),
                                                config);
}

}  // namespace ratslam::eval
