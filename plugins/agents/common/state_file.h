// The checkpoint file of an agent (ppo, a2c): plain values and arrays appended to a string,
// framed by the agent's magic line, a format version and an FNV-1a checksum, so that a missing,
// truncated or damaged file is an Error naming it instead of a wrong state. Torch-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

#include "spotter/error.h"

namespace spotter::agents::common {

/// Whose file it is: the names in its errors, its magic line and its format version.
struct StateFormat {
  const char* who;    ///< The agent as errors name it, e.g. "agent 'ppo'".
  const char* what;   ///< What the file holds, e.g. "PPO state".
  const char* magic;  ///< The first line, with its newline, e.g. "spotter-ppo-state\n".
  std::uint32_t version;
};

/// FNV-1a over the checkpoint's payload, to tell a damaged file from a good one.
inline std::uint64_t Checksum(const char* data, std::size_t size) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < size; ++i)
    h = (h ^ static_cast<unsigned char>(data[i])) * 0x100000001b3ULL;
  return h;
}

/// Appends plain values and arrays to a string.
class Writer {
 public:
  /// Appends the bytes of `value`.
  template <class T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  /// Appends a count, then `n` values.
  template <class T>
  void PutArray(const T* data, std::size_t n) {
    Put(static_cast<std::uint64_t>(n));
    out.append(reinterpret_cast<const char*>(data), n * sizeof(T));
  }
  /// Appends rows, columns, then the entries in memory order.
  template <class Derived>
  void PutMatrix(const Eigen::PlainObjectBase<Derived>& m) {
    Put(static_cast<std::int64_t>(m.rows()));
    Put(static_cast<std::int64_t>(m.cols()));
    PutArray(m.data(), static_cast<std::size_t>(m.size()));
  }
  std::string out;  ///< What was written.
};

/// Reads what a Writer wrote; every failure is a corrupt-file Error naming `file`.
class Reader {
 public:
  Reader(const std::string& in, std::string file, const StateFormat& format)
      : in_(in), file_(std::move(file)), format_(format) {}
  /// The next value.
  template <class T>
  T Get() {
    T value;
    Take(&value, sizeof(T));
    return value;
  }
  /// The next array, which must hold `expected` values.
  template <class T>
  void GetArray(T* data, std::size_t expected) {
    if (Get<std::uint64_t>() != expected) Fail("an array has the wrong size");
    Take(data, expected * sizeof(T));
  }
  /// The next matrix, which must have the given shape.
  template <class Derived>
  void GetMatrix(Eigen::PlainObjectBase<Derived>& m, Eigen::Index rows, Eigen::Index cols) {
    if (Get<std::int64_t>() != rows || Get<std::int64_t>() != cols)
      Fail("a matrix has the wrong shape");
    m.resize(rows, cols);
    GetArray(m.data(), static_cast<std::size_t>(m.size()));
  }
  /// The next value, without consuming it.
  template <class T>
  T Peek() {
    const std::size_t pos = pos_;
    const T value = Get<T>();
    pos_ = pos;
    return value;
  }
  /// @throws Error unless everything was read.
  void Finish() const {
    if (pos_ != in_.size()) Fail("it has trailing bytes");
  }
  /// @throws Error naming the file and saying `what` is wrong.
  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(std::string(format_.who) + ": '" + file_ + "' is not a usable " + format_.what +
                ": " + what);
  }

 private:
  void Take(void* out, std::size_t n) {
    if (n > in_.size() - pos_) Fail("it is truncated");
    std::memcpy(out, in_.data() + pos_, n);
    pos_ += n;
  }
  const std::string& in_;
  std::string file_;
  StateFormat format_;
  std::size_t pos_ = 0;
};

/// The file content for `payload`: magic line, version, checksum, payload.
inline std::string FrameState(const std::string& payload, const StateFormat& format) {
  std::string file = format.magic;
  file.append(reinterpret_cast<const char*>(&format.version), sizeof format.version);
  const std::uint64_t sum = Checksum(payload.data(), payload.size());
  file.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return file + payload;
}

/// The payload of `content`, read from `file`. @throws Error naming `file` if the magic line, the
/// version or the checksum is wrong.
inline std::string UnframeState(const std::string& content, const std::string& file,
                                const StateFormat& format) {
  const std::size_t magic = std::strlen(format.magic);
  const std::size_t header = magic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  const Reader check(content, file, format);
  if (content.size() < header || content.compare(0, magic, format.magic) != 0)
    check.Fail("it does not start with '" + std::string(format.magic, magic - 1) + "'");
  std::uint32_t version = 0;
  std::uint64_t sum = 0;
  std::memcpy(&version, content.data() + magic, sizeof version);
  std::memcpy(&sum, content.data() + magic + sizeof version, sizeof sum);
  if (version != format.version)
    check.Fail("format version " + std::to_string(version) + ", expected " +
               std::to_string(format.version));
  std::string payload = content.substr(header);
  if (Checksum(payload.data(), payload.size()) != sum) check.Fail("its checksum does not match");
  return payload;
}

}  // namespace spotter::agents::common
