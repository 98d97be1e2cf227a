#include "frontends/gsom_view_cells.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace ratslam::frontends {

void GsomParams::validate() const {
  gist.validate();
  if (!(novelty_threshold >= 0.0)) throw std::invalid_argument("gsom: novelty_threshold < 0");
  if (!(initial_learning_rate >= 0.0 && initial_learning_rate <= 1.0))
    throw std::invalid_argument("gsom: initial_learning_rate must be in [0, 1]");
  if (!(rho > 0.0)) throw std::invalid_argument("gsom: rho must be > 0");
  if (!(equidistance_tolerance >= 0.0))
    throw std::invalid_argument("gsom: equidistance_tolerance must be >= 0");
}

GsomViewCells::GsomViewCells(const GsomParams& params,
                             std::shared_ptr<engine::ComputeBackend> backend)
    : params_(params), gist_(params.gist), backend_(std::move(backend)) {
  params_.validate();
  if (!backend_) backend_ = engine::create_backend(engine::BackendKind::kCpu);
  store_ = backend_->create_gist_store(params_.gist.dimension());
}

ViewMatch GsomViewCells::process(const cv::Mat& image, ChannelOrder order) {
  std::vector<float> v = gist_.compute(image, order);
  normalise_l2(v);
  return process_descriptor(v);
}

double GsomViewCells::learning_rate(std::size_t i) const {
  return params_.initial_learning_rate *
         std::exp(-static_cast<double>(neurons_.at(i).grown_near) / params_.rho);
}

double GsomViewCells::objective(std::size_t i, const std::vector<float>& distances) const {
  const Neuron& n = neurons_.at(i);
  double penalty = 0.0;
  for (std::size_t p : n.neighbours) penalty += distances.at(p);
  if (!n.neighbours.empty()) penalty /= static_cast<double>(n.neighbours.size());
  return distances.at(i) + penalty;
}

int GsomViewCells::grow(const std::vector<float>& v, const std::vector<float>& distances) {
  const std::size_t id = neurons_.size();
  Neuron n;
  n.weights = v;
  if (!distances.empty()) {
    // Closest and second closest by eq. (5).
    std::size_t a = 0;
    for (std::size_t i = 1; i < distances.size(); ++i)
      if (distances[i] < distances[a]) a = i;
    std::size_t b = a;
    for (std::size_t i = 0; i < distances.size(); ++i)
      if (i != a && (b == a || distances[i] < distances[b])) b = i;
    const bool between =
        b != a && distances[b] - distances[a] <= params_.equidistance_tolerance * distances[a];
    auto link = [&](std::size_t p) {
      n.neighbours.push_back(p);
      neurons_[p].neighbours.push_back(id);
      ++neurons_[p].grown_near;
    };
    if (between) {
      auto unlink = [&](std::size_t p, std::size_t q) {
        auto& nb = neurons_[p].neighbours;
        nb.erase(std::remove(nb.begin(), nb.end(), q), nb.end());
      };
      unlink(a, b);
      unlink(b, a);
      link(a);
      link(b);
    } else {
      link(a);
    }
  }
  store_->append(v.data(), 1);
  neurons_.push_back(std::move(n));
  return static_cast<int>(id);
}

std::size_t GsomViewCells::winner(const std::vector<float>& d) const {
  std::size_t c = 0;  // eq. (6): ties go to the lowest id
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < neurons_.size(); ++i) {
    const double o = objective(i, d);
    if (o < best) {
      best = o;
      c = i;
    }
  }
  return c;
}

ViewMatch GsomViewCells::recognise(const cv::Mat& image, ChannelOrder order) {
  std::vector<float> v = gist_.compute(image, order);
  normalise_l2(v);
  ViewMatch m;
  if (neurons_.empty()) return m;
  std::vector<float> d;
  store_->match(v.data(), &d);
  const std::size_t c = winner(d);
  m.error = d[c];
  if (d[c] <= params_.novelty_threshold) m.id = static_cast<int>(c);
  return m;
}

namespace {

void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  out.insert(out.end(), p, p + sizeof v);
}

// Reads one uint64 at `at`, advancing it; throws when the record is too short.
std::uint64_t get_u64(const std::vector<std::uint8_t>& in, std::size_t& at) {
  if (in.size() - at < sizeof(std::uint64_t))
    throw std::invalid_argument("gsom neuron record is truncated");
  std::uint64_t v = 0;
  std::memcpy(&v, in.data() + at, sizeof v);
  at += sizeof v;
  return v;
}

}  // namespace

ViewCellsState GsomViewCells::state(std::size_t first) const {
  ViewCellsState state;
  state.kind = "gsom";
  state.first = first;
  for (std::size_t i = first; i < neurons_.size(); ++i) {
    const Neuron& n = neurons_[i];
    std::vector<std::uint8_t> r;
    put_u64(r, n.activations);
    put_u64(r, n.grown_near);
    put_u64(r, n.neighbours.size());
    for (std::size_t p : n.neighbours) put_u64(r, p);
    const auto* w = reinterpret_cast<const std::uint8_t*>(n.weights.data());
    r.insert(r.end(), w, w + n.weights.size() * sizeof(float));
    state.records.push_back(std::move(r));
  }
  return state;
}

void GsomViewCells::restore(const ViewCellsState& state) {
  neurons_.clear();
  store_ = backend_->create_gist_store(params_.gist.dimension());
  if (state.kind != "gsom")
    throw std::invalid_argument("view cells of kind '" + state.kind +
                                "' cannot be restored as GSOM neurons");
  if (state.first != 0) throw std::invalid_argument("view cells restore must start at cell 0");
  const std::size_t dimension = store_->dimension();
  std::vector<Neuron> neurons;
  for (std::size_t i = 0; i < state.records.size(); ++i) {
    const std::vector<std::uint8_t>& r = state.records[i];
    std::size_t at = 0;
    Neuron n;
    n.activations = get_u64(r, at);
    n.grown_near = get_u64(r, at);
    const std::uint64_t count = get_u64(r, at);
    if (count > state.records.size())
      throw std::invalid_argument("gsom neuron " + std::to_string(i) + " has " +
                                  std::to_string(count) + " neighbours, more than the neurons");
    for (std::uint64_t k = 0; k < count; ++k) {
      const std::uint64_t p = get_u64(r, at);
      if (p >= state.records.size())
        throw std::invalid_argument("gsom neuron " + std::to_string(i) +
                                    " names unknown neighbour " + std::to_string(p));
      n.neighbours.push_back(static_cast<std::size_t>(p));
    }
    if (r.size() - at != dimension * sizeof(float))
      throw std::invalid_argument("gsom neuron " + std::to_string(i) + " has " +
                                  std::to_string(r.size() - at) + " weight bytes, expected " +
                                  std::to_string(dimension * sizeof(float)));
    n.weights.resize(dimension);
    std::memcpy(n.weights.data(), r.data() + at, dimension * sizeof(float));
    neurons.push_back(std::move(n));
  }
  for (const Neuron& n : neurons) store_->append(n.weights.data(), 1);
  neurons_ = std::move(neurons);
}

ViewMatch GsomViewCells::process_descriptor(const std::vector<float>& v) {
  if (v.size() != store_->dimension())
    throw std::invalid_argument("gsom: descriptor dimension mismatch");
  ViewMatch m;
  if (neurons_.empty()) {
    m.id = grow(v, {});
    m.is_new = true;
    return m;
  }
  std::vector<float> d;
  store_->match(v.data(), &d);  // eq. (5) for every neuron, in the backend
  const std::size_t c = winner(d);
  m.error = d[c];
  if (d[c] > params_.novelty_threshold) {
    m.id = grow(v, d);
    m.is_new = true;
    return m;
  }
  // Eq. (7), winner only, with the eq. (8) rate; then back onto the unit sphere.
  Neuron& n = neurons_[c];
  const double alpha = learning_rate(c);
  for (std::size_t j = 0; j < v.size(); ++j)
    n.weights[j] += static_cast<float>(alpha * (v[j] - n.weights[j]));
  normalise_l2(n.weights);
  store_->update(c, n.weights.data());
  ++n.activations;
  m.id = static_cast<int>(c);
  return m;
}

}  // namespace ratslam::frontends
