#include "runtime/encode/nn_serialize.h"

#include <bit>
#include <cstring>

#include "runtime/core/atomic_file.h"
#include "runtime/core/random.h"

namespace srl::runtime::encode {

static_assert(std::endian::native == std::endian::little, "weight files are little-endian");

void WeightFile::Add(std::string name, Eigen::MatrixXd array) {
  arrays.emplace_back(std::move(name), std::move(array));
}

const Eigen::MatrixXd& WeightFile::Get(const std::string& name) const {
  for (const auto& [key, value] : arrays) {
    if (key == name) return value;
  }
  throw WeightFileError("weight file for '" + kind + "' has no array '" + name + "'");
}

namespace {

constexpr char kMagic[4] = {'S', 'R', 'L', 'W'};
constexpr size_t kHeaderBytes = 4 + 4 + 8 + 8;

template <typename T>
void Put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

void PutString(std::string& out, const std::string& text) {
  Put<uint32_t>(out, static_cast<uint32_t>(text.size()));
  out += text;
}

// Reads fields from a byte range, failing with the origin's name instead of running past it.
class Reader {
 public:
  Reader(const std::string& bytes, size_t begin, std::string origin)
      : bytes_(bytes), pos_(begin), origin_(std::move(origin)) {}

  template <typename T>
  T Get() {
    Need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string GetString() {
    const uint32_t length = Get<uint32_t>();
    Need(length);
    std::string text = bytes_.substr(pos_, length);
    pos_ += length;
    return text;
  }
  void GetDoubles(double* out, size_t count) {
    if (count > (bytes_.size() - pos_) / sizeof(double)) Fail("truncated array data");
    if (count == 0) return;  // an empty array may have no storage (null data)
    std::memcpy(out, bytes_.data() + pos_, count * sizeof(double));
    pos_ += count * sizeof(double);
  }
  bool AtEnd() const { return pos_ == bytes_.size(); }
  size_t remaining() const { return bytes_.size() - pos_; }
  [[noreturn]] void Fail(const std::string& what) const {
    throw WeightFileError(origin_ + ": corrupt weight file: " + what);
  }

 private:
  void Need(size_t count) const {
    if (count > bytes_.size() - pos_) Fail("truncated");
  }
  const std::string& bytes_;
  size_t pos_;
  std::string origin_;
};

}  // namespace

std::string SerializeWeightFile(const WeightFile& file) {
  std::string payload;
  PutString(payload, file.kind);
  Put<uint32_t>(payload, static_cast<uint32_t>(file.arrays.size()));
  for (const auto& [name, array] : file.arrays) {
    PutString(payload, name);
    Put<int64_t>(payload, array.rows());
    Put<int64_t>(payload, array.cols());
    if (array.size() > 0) {
      payload.append(reinterpret_cast<const char*>(array.data()), array.size() * sizeof(double));
    }
  }
  std::string out(kMagic, sizeof(kMagic));
  Put<uint32_t>(out, kWeightFileVersion);
  Put<uint64_t>(out, payload.size());
  Put<uint64_t>(out, Fnv1a64(payload));
  out += payload;
  return out;
}

WeightFile ParseWeightFile(const std::string& bytes, const std::string& origin) {
  Reader header(bytes, 0, origin);
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    throw WeightFileError(origin + ": not an srl weight file");
  }
  header.Get<uint32_t>();  // the magic, checked above
  const uint32_t version = header.Get<uint32_t>();
  if (version != kWeightFileVersion) {
    throw WeightFileError(origin + ": weight file version " + std::to_string(version) +
                          ", this build reads version " + std::to_string(kWeightFileVersion));
  }
  const uint64_t payload_size = header.Get<uint64_t>();
  const uint64_t checksum = header.Get<uint64_t>();
  if (payload_size != bytes.size() - kHeaderBytes) {
    header.Fail("expected " + std::to_string(payload_size) + " payload bytes, found " +
                std::to_string(bytes.size() - kHeaderBytes) + " (truncated?)");
  }
  if (Fnv1a64(std::string_view(bytes).substr(kHeaderBytes)) != checksum) {
    header.Fail("checksum mismatch");
  }
  Reader reader(bytes, kHeaderBytes, origin);
  WeightFile file;
  file.kind = reader.GetString();
  const uint32_t count = reader.Get<uint32_t>();
  for (uint32_t i = 0; i < count; ++i) {
    std::string name = reader.GetString();
    const int64_t rows = reader.Get<int64_t>();
    const int64_t cols = reader.Get<int64_t>();
    if (rows < 0 || cols < 0 ||
        (cols > 0 && static_cast<uint64_t>(rows) > reader.remaining() / 8 / cols)) {
      reader.Fail("bad shape of array '" + name + "'");
    }
    Eigen::MatrixXd array(rows, cols);
    reader.GetDoubles(array.data(), static_cast<size_t>(rows * cols));
    file.Add(std::move(name), std::move(array));
  }
  if (!reader.AtEnd()) reader.Fail("trailing bytes");
  return file;
}

void SaveWeightFile(const WeightFile& file, const std::filesystem::path& path) {
  WriteFileAtomically(path.string(), SerializeWeightFile(file));
}

WeightFile LoadWeightFile(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = ReadFile(path.string());
  } catch (const std::runtime_error& error) {
    throw WeightFileError(error.what());
  }
  return ParseWeightFile(bytes, path.string());
}

}  // namespace srl::runtime::encode
