#include "lang/source.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace srl::lang {
namespace {

std::string WriteTempFile(const std::string& name, const std::string& contents) {
  std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

std::string Quoted(const std::string& text) {
  std::string out = "'";
  out += text;
  out += '\'';
  return out;
}

TEST(SourceFileTest, PositionsCountLinesAndColumnsFromOne) {
  SourceFile file = SourceFile::FromString("f.srl", "ab\ncd\n");
  EXPECT_EQ(file.line_count(), 3);
  EXPECT_EQ(file.PositionOf(0).line, 1);
  EXPECT_EQ(file.PositionOf(0).column, 1);
  EXPECT_EQ(file.PositionOf(2).column, 3);  // the newline itself
  EXPECT_EQ(file.PositionOf(3).line, 2);
  EXPECT_EQ(file.PositionOf(4).column, 2);
  EXPECT_EQ(file.PositionOf(6).line, 3);
  EXPECT_EQ(file.PositionOf(6).column, 1);
}

TEST(SourceFileTest, ColumnsCountUtf8Characters) {
  // "é" is two bytes, "€" three: the '=' after them is still column 4.
  SourceFile file = SourceFile::FromString("f.srl", "é€ = 1");
  EXPECT_EQ(file.PositionOf(6).column, 4);
  EXPECT_EQ(file.text()[6], '=');
}

TEST(SourceFileTest, PositionPastTheEndIsClamped) {
  SourceFile file = SourceFile::FromString("f.srl", "ab");
  EXPECT_EQ(file.PositionOf(100).line, 1);
  EXPECT_EQ(file.PositionOf(100).column, 3);
}

TEST(SourceFileTest, LineReturnsTextWithoutNewline) {
  SourceFile file = SourceFile::FromString("f.srl", "first\r\nsecond\nthird");
  EXPECT_EQ(file.Line(1), "first");
  EXPECT_EQ(file.Line(2), "second");
  EXPECT_EQ(file.Line(3), "third");
  EXPECT_EQ(file.Line(0), "");
  EXPECT_EQ(file.Line(4), "");
}

TEST(SourceFileTest, EmptyFileHasOneEmptyLine) {
  SourceFile file = SourceFile::FromString("f.srl", "");
  EXPECT_EQ(file.line_count(), 1);
  EXPECT_EQ(file.Line(1), "");
  EXPECT_EQ(file.PositionOf(0).column, 1);
}

TEST(SourceFileTest, LoadReadsTheFileUnderItsPath) {
  std::string path = WriteTempFile("load.srl", "world pendulum {}\n");
  std::string error;
  std::optional<SourceFile> file = SourceFile::Load(path, &error);
  ASSERT_TRUE(file.has_value()) << error;
  EXPECT_EQ(file->name(), path);
  EXPECT_EQ(file->text(), "world pendulum {}\n");
}

TEST(SourceFileTest, LoadOfMissingFileSaysWhy) {
  std::string error;
  EXPECT_FALSE(SourceFile::Load("/nonexistent/x.srl", &error).has_value());
  EXPECT_EQ(error, "cannot open '/nonexistent/x.srl': no such file or directory");
}

TEST(SourceFileTest, LoadOfDirectoryIsRefused) {
  std::string error;
  EXPECT_FALSE(SourceFile::Load(testing::TempDir(), &error).has_value());
  EXPECT_EQ(error, Quoted(testing::TempDir()) + " is a directory");
}

TEST(SourceFileTest, LoadRefusesFilesOverFourMebibytes) {
  std::string path = WriteTempFile("big.srl", std::string((4u << 20) + 1, '#'));
  std::string error;
  EXPECT_FALSE(SourceFile::Load(path, &error).has_value());
  EXPECT_EQ(error, Quoted(path) + " is larger than 4 MiB; experiment files must be smaller");
  std::filesystem::remove(path);
}

TEST(SourceFileTest, LoadAcceptsExactlyFourMebibytes) {
  std::string path = WriteTempFile("limit.srl", std::string(4u << 20, '\n'));
  std::string error;
  std::optional<SourceFile> file = SourceFile::Load(path, &error);
  ASSERT_TRUE(file.has_value()) << error;
  EXPECT_EQ(file->line_count(), (4 << 20) + 1);
  std::filesystem::remove(path);
}

TEST(SourceFileTest, LoadKeepsBinaryDataIntact) {
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  std::string path = WriteTempFile("binary.srl", bytes);
  std::string error;
  std::optional<SourceFile> file = SourceFile::Load(path, &error);
  ASSERT_TRUE(file.has_value()) << error;
  EXPECT_EQ(file->text(), bytes);
  EXPECT_EQ(file->line_count(), 2);  // one '\n' among the bytes
}

TEST(SourceRangeTest, JoinCoversBothRanges) {
  SourceFile file = SourceFile::FromString("f.srl", "abcdef");
  SourceRange a{&file, 1, 2};
  SourceRange b{&file, 4, 6};
  SourceRange joined = SourceRange::Join(b, a);
  EXPECT_EQ(joined.file, &file);
  EXPECT_EQ(joined.begin, 1u);
  EXPECT_EQ(joined.end, 6u);
}

TEST(SourceRangeTest, JoinWithAnInvalidRangeKeepsTheValidOne) {
  SourceFile file = SourceFile::FromString("f.srl", "abcdef");
  SourceRange a{&file, 1, 2};
  EXPECT_EQ(SourceRange::Join(a, SourceRange{}).end, 2u);
  EXPECT_EQ(SourceRange::Join(SourceRange{}, a).begin, 1u);
  EXPECT_FALSE(SourceRange::Join(SourceRange{}, SourceRange{}).valid());
}

TEST(SourceSetTest, FindsFilesByNameAndKeepsAddressesStable) {
  SourceSet set;
  const SourceFile& first = set.Add(SourceFile::FromString("a.srl", "a"));
  for (int i = 0; i < 100; ++i) {
    std::string name = "f";
    name += std::to_string(i);
    name += ".srl";
    set.Add(SourceFile::FromString(name, ""));
  }
  EXPECT_EQ(set.Find("a.srl"), &first);
  EXPECT_EQ(first.text(), "a");
  EXPECT_NE(set.Find("f42.srl"), nullptr);
  EXPECT_EQ(set.Find("missing.srl"), nullptr);
}

}  // namespace
}  // namespace srl::lang
