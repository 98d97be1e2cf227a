// Packing of the sequence view cells' frames into ViewCellsState::front_end.
#include "sequence_matching/sequence_state.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

namespace ratslam::sequence_matching {
namespace {

template <typename T>
void put(std::vector<std::uint8_t>& out, const T& value) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
  out.insert(out.end(), p, p + sizeof(T));
}

// Reads from a bounded record; every read checks what is left.
class Reader {
 public:
  explicit Reader(const std::vector<std::uint8_t>& data) : data_(data) {}
  template <typename T>
  T get() {
    T value;
    std::memcpy(&value, take(sizeof(T)), sizeof(T));
    return value;
  }
  const std::uint8_t* take(std::uint64_t count) {
    if (count > data_.size() - at_)
      throw std::invalid_argument("sequence view cells state: truncated (" +
                                  std::to_string(data_.size()) + " bytes)");
    const std::uint8_t* p = data_.data() + at_;
    at_ += count;
    return p;
  }
  bool done() const { return at_ == data_.size(); }

 private:
  const std::vector<std::uint8_t>& data_;
  std::size_t at_ = 0;
};

void read_template_ids(Reader& in, std::uint64_t count, SequenceFrames* frames) {
  frames->template_of_frame.resize(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const auto id = in.get<std::int32_t>();
    if (id < 0)
      throw std::invalid_argument("sequence view cells state: frame " + std::to_string(i) +
                                  " has template " + std::to_string(id));
    frames->template_of_frame[i] = id;
  }
  frames->traversal_start = in.done() ? 0 : in.get<std::uint64_t>();
  if (!in.done()) throw std::invalid_argument("sequence view cells state: trailing bytes");
}

// Kind 2: every frame's bytes, then every frame's floats (sequence_state.hpp).
void read_fused_frames(Reader& in, std::uint8_t kind, std::size_t total,
                       const DescriptorLayout& layout, SequenceFrames* frames) {
  if (kind != 2 || !layout.fused())
    throw std::invalid_argument(std::string("sequence view cells state: ") +
                                (kind == 2 ? "fused descriptors, this front end's are not fused"
                                           : "descriptors not fused, this front end's are"));
  const auto byte_size = in.get<std::uint64_t>();
  const auto value_size = in.get<std::uint64_t>();
  if (byte_size != layout.byte_size() || value_size != layout.value_size())
    throw std::invalid_argument(
        "sequence view cells state: fused descriptors of " + std::to_string(byte_size) +
        " bytes and " + std::to_string(value_size) + " floats, this front end makes " +
        std::to_string(layout.byte_size()) + " and " + std::to_string(layout.value_size()));
  const auto count = in.get<std::uint64_t>();
  const std::uint64_t per = byte_size + value_size * sizeof(float);
  if (per != 0 && count > total / per)
    throw std::invalid_argument("sequence view cells state: truncated (" + std::to_string(count) +
                                " frames announced)");
  const std::uint8_t* bytes = in.take(count * byte_size);
  frames->bytes.assign(bytes, bytes + count * byte_size);
  const std::uint8_t* values = in.take(count * value_size * sizeof(float));
  frames->values.resize(count * value_size);
  if (!frames->values.empty())
    std::memcpy(frames->values.data(), values, count * value_size * sizeof(float));
  read_template_ids(in, count, frames);
}

}  // namespace

std::vector<std::uint8_t> pack_sequence_state(const std::vector<std::uint8_t>& front_end,
                                              const SequenceFrames& frames,
                                              const DescriptorLayout& layout) {
  std::vector<std::uint8_t> out;
  put<std::uint64_t>(out, front_end.size());
  out.insert(out.end(), front_end.begin(), front_end.end());
  if (layout.fused()) {
    put<std::uint8_t>(out, 2);
    put<std::uint64_t>(out, layout.byte_size());
    put<std::uint64_t>(out, layout.value_size());
    put<std::uint64_t>(out, frames.template_of_frame.size());
    out.insert(out.end(), frames.bytes.begin(), frames.bytes.end());
    const auto* p = reinterpret_cast<const std::uint8_t*>(frames.values.data());
    out.insert(out.end(), p, p + frames.values.size() * sizeof(float));
    for (int id : frames.template_of_frame) put<std::int32_t>(out, id);
    if (frames.traversal_start != 0) put<std::uint64_t>(out, frames.traversal_start);
    return out;
  }
  put<std::uint8_t>(out, layout.bytes ? 1 : 0);
  put<std::uint64_t>(out, layout.size());
  put<std::uint64_t>(out, frames.template_of_frame.size());
  if (layout.bytes) {
    out.insert(out.end(), frames.bytes.begin(), frames.bytes.end());
  } else {
    const auto* p = reinterpret_cast<const std::uint8_t*>(frames.values.data());
    out.insert(out.end(), p, p + frames.values.size() * sizeof(float));
  }
  for (int id : frames.template_of_frame) put<std::int32_t>(out, id);
  if (frames.traversal_start != 0) put<std::uint64_t>(out, frames.traversal_start);
  return out;
}

std::vector<std::uint8_t> unpack_sequence_state(const std::vector<std::uint8_t>& packed,
                                                const DescriptorLayout& layout,
                                                SequenceFrames* frames) {
  Reader in(packed);
  const auto own_size = in.get<std::uint64_t>();
  const std::uint8_t* own = in.take(own_size);
  std::vector<std::uint8_t> front_end(own, own + own_size);
  const auto kind = in.get<std::uint8_t>();
  if (kind == 2 || layout.fused()) {
    read_fused_frames(in, kind, packed.size(), layout, frames);
    return front_end;
  }
  const bool bytes = kind == 1;
  const auto size = in.get<std::uint64_t>();
  if (bytes != layout.bytes || size != layout.size())
    throw std::invalid_argument("sequence view cells state: descriptors of " +
                                std::to_string(size) + (bytes ? " bytes" : " floats") +
                                ", this front end makes " + std::to_string(layout.size()) +
                                (layout.bytes ? " bytes" : " floats"));
  const auto count = in.get<std::uint64_t>();
  const std::uint64_t element = bytes ? 1 : sizeof(float);
  if (size != 0 && count > packed.size() / (size * element))
    throw std::invalid_argument("sequence view cells state: truncated (" + std::to_string(count) +
                                " frames announced)");
  const std::uint8_t* descriptors = in.take(count * size * element);
  frames->bytes.clear();
  frames->values.clear();
  if (bytes) {
    frames->bytes.assign(descriptors, descriptors + count * size);
  } else {
    frames->values.resize(count * size);
    if (count * size > 0)  // no frames: data() may be null, which memcpy may not take
      std::memcpy(frames->values.data(), descriptors, count * size * sizeof(float));
  }
  read_template_ids(in, count, frames);
  return front_end;
}

}  // namespace ratslam::sequence_matching
