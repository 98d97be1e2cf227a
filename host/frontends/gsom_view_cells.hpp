// GSOM view cells of Gist+RatSLAM (Kazmi & Mertsching 2016, section 3.3): the L2-normalised Gist
// of each frame is presented to a growing self-organising map. Distance eq. (5) (squared L2),
// best matching unit with the neighbourhood penalty eq. (6), winner-only adaptation eq. (7) with
// the learning rate eq. (8), unit-norm weights, growth next to the closest neuron (or between two
// equidistant ones) when the input is novel, and an activation count per neuron. The recognised
// (or grown) neuron is the ViewMatch id, so it drives the pose cells exactly as a template does.
//
// Choices the paper leaves open (documented here, see also docs/results.md):
// - The neighbourhood N_i of a neuron is its set of topological neighbours: the edges made when
//   neurons are grown (new -- closest, or new -- both equidistant neurons, replacing the edge
//   between those two). N in eq. (6) is |N_i|; a neuron without neighbours has no penalty.
// - Novelty: the input is novel when the eq. (5) distance of the eq. (6) winner exceeds
//   novelty_threshold. The new neuron's weight is the input itself (it "learns the pattern").
// - Eq. (8): sum N_i = the number of neurons grown next to neuron i.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "frontends/gist_descriptor.hpp"
#include "ratslam/engine/backend.hpp"
#include "slam/view_cells.hpp"

namespace ratslam::frontends {

struct GsomParams {
  //! The Gist descriptor (default: 512-D grey, 256x256, 4x8 orientations, 4x4 blocks).
  GistParams gist;
  //! Squared L2 distance (eq. 5) between unit vectors, so in [0, 4] (Gist is non-negative: [0,
  //! 2]). Above it the input is novel and a neuron is grown. Not given in the paper; the best-F1
  //! thresholds of the sweeps in docs/results.md lie between 0.09 and 0.155.
  double novelty_threshold = 0.1;
  //! Initial learning rate a0 of eq. (8) (paper: 0.1).
  double initial_learning_rate = 0.1;
  //! rho of eq. (8): allowed number of new nodes near a neuron (not given in the paper).
  double rho = 5.0;
  //! Two closest neurons count as "equally close" when their distances differ by at most this
  //! fraction of the closer one; the new neuron then goes between them.
  double equidistance_tolerance = 0.02;

  //! Throws std::invalid_argument for an unusable value.
  void validate() const;
};

class GsomViewCells final : public ViewCells {
 public:
  //! backend: where the neuron weights live and the batch distance runs (null: cpu backend).
  explicit GsomViewCells(const GsomParams& params = {},
                         std::shared_ptr<engine::ComputeBackend> backend = nullptr);

  //! Gist, L2 normalisation, then process_descriptor.
  ViewMatch process(const cv::Mat& image, ChannelOrder order) override;
  std::size_t size() const override { return neurons_.size(); }
  //! The eq. (6) winner if its eq. (5) distance is within novelty_threshold, else id -1; no
  //! adaptation, no growth.
  ViewMatch recognise(const cv::Mat& image, ChannelOrder order) override;
  //! Kind "gsom"; one record per neuron, native-endian: activations and grown_near (uint64
  //! each), the neighbour count n (uint64), n neighbour ids (uint64), then the gist-dimension
  //! float weights.
  ViewCellsState state(std::size_t first = 0) const override;
  bool cells_change() const override { return true; }
  void restore(const ViewCellsState& state) override;

  //! One GSOM step on an already normalised descriptor of gist dimension (used by process, the
  //! eval front end and tests).
  ViewMatch process_descriptor(const std::vector<float>& v);

  const GsomParams& params() const { return params_; }
  const std::vector<float>& weights(std::size_t i) const { return neurons_.at(i).weights; }
  const std::vector<std::size_t>& neighbours(std::size_t i) const {
    return neurons_.at(i).neighbours;
  }
  //! V_i: how often neuron i was activated (its creation counts as one).
  std::size_t activation_count(std::size_t i) const { return neurons_.at(i).activations; }
  //! sum N_i of eq. (8): neurons grown next to neuron i.
  std::size_t grown_near(std::size_t i) const { return neurons_.at(i).grown_near; }
  //! Eq. (8): a0 * exp(-grown_near(i) / rho).
  double learning_rate(std::size_t i) const;
  //! Eq. (6) objective of neuron i given every eq. (5) distance.
  double objective(std::size_t i, const std::vector<float>& distances) const;

 private:
  struct Neuron {
    std::vector<float> weights;
    std::vector<std::size_t> neighbours;
    std::size_t activations = 1;
    std::size_t grown_near = 0;
  };
  int grow(const std::vector<float>& v, const std::vector<float>& distances);
  //! The eq. (6) winner over the eq. (5) distances d of every neuron (neurons_ not empty).
  std::size_t winner(const std::vector<float>& d) const;

  GsomParams params_;
  GistDescriptor gist_;
  std::shared_ptr<engine::ComputeBackend> backend_;
  std::unique_ptr<engine::GistStore> store_;
  std::vector<Neuron> neurons_;
};

}  // namespace ratslam::frontends
