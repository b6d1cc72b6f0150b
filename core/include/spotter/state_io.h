// Byte-exact state blobs for Env::SaveState()/LoadState() and checkpoints: plain values appended
// to a string and read back in the same order, with a tag and a size check.
#pragma once

#include <cstring>
#include <string>
#include <type_traits>

#include "spotter/error.h"
#include "spotter/rng.h"

namespace spotter {

/// Appends trivially copyable values to a string, after a tag naming the format.
class StateWriter {
 public:
  StateWriter(std::string& out, const std::string& tag) : out_(out) {
    out_.clear();
    Put(static_cast<std::uint32_t>(tag.size()));
    out_.append(tag);
  }
  template <class T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "StateWriter::Put needs plain data");
    out_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void PutArray(const double* values, std::size_t n) {
    out_.append(reinterpret_cast<const char*>(values), n * sizeof(double));
  }
  /// The generator state field by field (the struct has padding, whose bytes are undefined).
  void PutRng(const Rng& rng) {
    const Rng::State st = rng.state();
    for (auto word : st.s) Put(word);
    Put(st.spare_normal);
    Put(st.has_spare_normal);
  }

 private:
  std::string& out_;
};

/// Reads what a StateWriter wrote. @throws Error naming `who` if the tag or the size is wrong.
class StateReader {
 public:
  StateReader(const std::string& in, const std::string& tag, std::string who)
      : in_(in), who_(std::move(who)) {
    const auto size = Get<std::uint32_t>();
    if (size != tag.size() || in_.compare(pos_, size, tag) != 0) {
      throw Error(who_ + ": the saved state is not a '" + tag + "' state");
    }
    pos_ += size;
  }
  template <class T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>, "StateReader::Get needs plain data");
    T value;
    Take(&value, sizeof(T));
    return value;
  }
  void GetArray(double* values, std::size_t n) { Take(values, n * sizeof(double)); }
  void GetRng(Rng& rng) {
    Rng::State st{};
    for (auto& word : st.s) word = Get<std::uint64_t>();
    st.spare_normal = Get<double>();
    st.has_spare_normal = Get<bool>();
    rng.set_state(st);
  }
  /// @throws Error if bytes are left over.
  void Finish() const {
    if (pos_ != in_.size()) throw Error(who_ + ": the saved state has trailing bytes");
  }

 private:
  void Take(void* out, std::size_t n) {
    if (pos_ + n > in_.size()) throw Error(who_ + ": the saved state is truncated");
    std::memcpy(out, in_.data() + pos_, n);
    pos_ += n;
  }
  const std::string& in_;
  std::string who_;
  std::size_t pos_ = 0;
};

}  // namespace spotter
