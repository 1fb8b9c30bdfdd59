#include "runtime/encode/nn_serialize.h"

#include <cstring>

#include "runtime/core/atomic_file.h"
#include "runtime/core/binary_io.h"
#include "runtime/core/random.h"

namespace srl::runtime::encode {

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

[[noreturn]] void Corrupt(const std::string& origin, const std::string& what) {
  throw WeightFileError(origin + ": corrupt weight file: " + what);
}

}  // namespace

// Header: magic, version (uint32), payload size and checksum (uint64). Payload: the kind and
// the array count, then per array its name and matrix; strings carry uint32 lengths.
std::string SerializeWeightFile(const WeightFile& file) {
  BinaryWriter payload;
  payload.PutString<uint32_t>(file.kind);
  payload.Put<uint32_t>(static_cast<uint32_t>(file.arrays.size()));
  for (const auto& [name, array] : file.arrays) {
    payload.PutString<uint32_t>(name);
    payload.PutMatrix(array);
  }
  BinaryWriter out;
  out.PutBytes(std::string_view(kMagic, sizeof(kMagic)));
  out.Put<uint32_t>(kWeightFileVersion);
  out.Put<uint64_t>(payload.bytes().size());
  out.Put<uint64_t>(Fnv1a64(payload.bytes()));
  out.PutBytes(payload.bytes());
  return std::move(out.bytes());
}

WeightFile ParseWeightFile(const std::string& bytes, const std::string& origin) {
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    throw WeightFileError(origin + ": not an srl weight file");
  }
  BinaryReader header(
      std::string_view(bytes).substr(sizeof(kMagic), kHeaderBytes - sizeof(kMagic)));
  const uint32_t version = header.Get<uint32_t>();
  if (version != kWeightFileVersion) {
    throw WeightFileError(origin + ": weight file version " + std::to_string(version) +
                          ", this build reads version " + std::to_string(kWeightFileVersion));
  }
  const uint64_t payload_size = header.Get<uint64_t>();
  const uint64_t checksum = header.Get<uint64_t>();
  if (payload_size != bytes.size() - kHeaderBytes) {
    Corrupt(origin, "expected " + std::to_string(payload_size) + " payload bytes, found " +
                        std::to_string(bytes.size() - kHeaderBytes) + " (truncated?)");
  }
  if (Fnv1a64(std::string_view(bytes).substr(kHeaderBytes)) != checksum) {
    Corrupt(origin, "checksum mismatch");
  }
  WeightFile file;
  try {
    BinaryReader reader(std::string_view(bytes).substr(kHeaderBytes));
    file.kind = reader.GetString<uint32_t>();
    const uint32_t count = reader.Get<uint32_t>();
    for (uint32_t i = 0; i < count; ++i) {
      std::string name = reader.GetString<uint32_t>();
      file.Add(std::move(name), reader.GetMatrix());
    }
    if (!reader.AtEnd()) Corrupt(origin, "trailing bytes");
  } catch (const BinaryFormatError& e) {
    Corrupt(origin, e.what());
  }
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
