// Little-endian binary records: the one writer and reader of srl's binary files (encoder
// weight files, run checkpoints). Values are copied as their bytes; a matrix is its rows and
// columns (int64) and then its column-major doubles; a string is its length and its bytes,
// the length type chosen by the format. The reader never reads past its end.
#pragma once

#include <Eigen/Core>
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace srl::runtime {

static_assert(std::endian::native == std::endian::little, "binary files are little-endian");

/// A record that ends early or holds an impossible size; the file's reader adds its name.
class BinaryFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class BinaryWriter {
 public:
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  template <typename Length = uint64_t>
  void PutString(std::string_view text) {
    Put<Length>(static_cast<Length>(text.size()));
    bytes_ += text;
  }
  void PutMatrix(const Eigen::MatrixXd& m) {
    Put<int64_t>(m.rows());
    Put<int64_t>(m.cols());
    // An empty matrix may have no storage (a null data pointer).
    if (m.size() > 0) {
      bytes_.append(reinterpret_cast<const char*>(m.data()), sizeof(double) * m.size());
    }
  }
  void PutBytes(std::string_view bytes) { bytes_ += bytes; }

  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class BinaryReader {
 public:
  explicit BinaryReader(std::string_view bytes) : bytes_(bytes) {}

  template <typename T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>);
    Need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  template <typename Length = uint64_t>
  std::string GetString() {
    const Length size = Get<Length>();
    Need(size);
    std::string text(bytes_.substr(pos_, size));
    pos_ += size;
    return text;
  }
  /// @throws BinaryFormatError for a negative shape or more values than the bytes left.
  Eigen::MatrixXd GetMatrix() {
    const int64_t rows = Get<int64_t>(), cols = Get<int64_t>();
    if (rows < 0 || cols < 0 ||
        (cols > 0 && static_cast<uint64_t>(rows) > remaining() / sizeof(double) / cols)) {
      throw BinaryFormatError("bad matrix shape " + std::to_string(rows) + " x " +
                              std::to_string(cols));
    }
    Eigen::MatrixXd m(rows, cols);
    // memcpy's pointers may not be null even for 0 bytes (the compiler may then drop the null
    // check in Eigen's aligned free).
    if (m.size() > 0) std::memcpy(m.data(), bytes_.data() + pos_, sizeof(double) * m.size());
    pos_ += sizeof(double) * m.size();
    return m;
  }

  bool AtEnd() const { return pos_ == bytes_.size(); }
  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  void Need(uint64_t size) const {
    if (size > remaining()) throw BinaryFormatError("truncated");
  }

  std::string_view bytes_;
  size_t pos_ = 0;
};

}  // namespace srl::runtime
