#include "runtime/encode/nn_serialize.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace srl::runtime::encode {
namespace {

WeightFile Example() {
  WeightFile file;
  file.kind = "vae";
  Eigen::MatrixXd a(2, 3);
  a << 1, 2, 3, 4, 5, -6.5e-300;
  file.Add("a", a);
  file.Add("empty", Eigen::MatrixXd(0, 4));
  return file;
}

TEST(WeightFileTest, RoundTripIsExact) {
  const std::string bytes = SerializeWeightFile(Example());
  const WeightFile back = ParseWeightFile(bytes, "mem");
  EXPECT_EQ(back.kind, "vae");
  EXPECT_EQ(back.Get("a"), Example().Get("a"));
  EXPECT_EQ(back.Get("empty").cols(), 4);
  EXPECT_THROW(back.Get("missing"), WeightFileError);
  EXPECT_EQ(SerializeWeightFile(back), bytes);
}

TEST(WeightFileTest, EveryTruncationAndEveryFlippedByteIsRejected) {
  const std::string bytes = SerializeWeightFile(Example());
  for (size_t length = 0; length < bytes.size(); ++length) {
    EXPECT_THROW(ParseWeightFile(bytes.substr(0, length), "mem"), WeightFileError) << length;
  }
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::string corrupt = bytes;
    corrupt[i] ^= 0x01;
    EXPECT_THROW(ParseWeightFile(corrupt, "mem"), WeightFileError) << i;
  }
}

TEST(WeightFileTest, OtherVersionIsNamed) {
  std::string bytes = SerializeWeightFile(Example());
  bytes[4] = 2;  // version field follows the 4-byte magic
  try {
    ParseWeightFile(bytes, "old.weights");
    ADD_FAILURE() << "no error";
  } catch (const WeightFileError& error) {
    EXPECT_STREQ(error.what(), "old.weights: weight file version 2, this build reads version 1");
  }
}

TEST(WeightFileTest, SaveReplacesAtomicallyAndLoadReadsBack) {
  const auto path = std::filesystem::path(SRL_BINARY_DIR) / "encode_test_tmp" / "w.weights";
  SaveWeightFile(Example(), path);
  EXPECT_EQ(LoadWeightFile(path).Get("a"), Example().Get("a"));
  EXPECT_THROW(LoadWeightFile(path.string() + ".missing"), WeightFileError);
}

}  // namespace
}  // namespace srl::runtime::encode
