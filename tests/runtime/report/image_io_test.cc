#include "runtime/report/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace srl::runtime {
namespace {

namespace fs = std::filesystem;

class ImageIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() /
              ("srl-image-io-" +
               std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }
  std::string Path(const std::string& name) const { return (folder_ / name).string(); }

  fs::path folder_;
};

Image Ramp() {
  Image image;
  image.pixels.resize(2, 3);
  image.pixels << 0.0, 0.5, 1.0, -0.5, 2.0, 0.25;
  return image;
}

TEST_F(ImageIoTest, UnsignedAndSignedGreyLevels) {
  const std::vector<unsigned char> plain = ToGreyLevels(Ramp(), {});
  EXPECT_EQ(plain, (std::vector<unsigned char>{0, 128, 255, 0, 255, 64}));
  PngOptions difference;
  difference.is_signed = true;
  const std::vector<unsigned char> signed_levels = ToGreyLevels(Ramp(), difference);
  EXPECT_EQ(signed_levels, (std::vector<unsigned char>{128, 191, 255, 64, 255, 159}));
}

TEST_F(ImageIoTest, WritesUpscaledPngThatReadsBack) {
  PngOptions options;
  options.upscale = 3;
  const std::string path = Path("sub/ramp.png");  // the folder does not exist yet
  WritePng(Ramp(), path, options);
  const cv::Mat back = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8U);
  ASSERT_EQ(back.rows, 6);
  ASSERT_EQ(back.cols, 9);
  EXPECT_EQ(back.at<unsigned char>(0, 0), 0);
  EXPECT_EQ(back.at<unsigned char>(2, 5), 128);  // pixel (0, 1), nearest neighbour
  EXPECT_EQ(back.at<unsigned char>(5, 8), 64);   // pixel (1, 2)
  // Only the final file remains: the temporary was renamed onto it.
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder_ / "sub")) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST_F(ImageIoTest, ContactSheetLaysFramesOutInAGrid) {
  std::vector<Image> frames;
  for (int i = 0; i < 5; ++i) {
    Image frame;
    frame.pixels = ImageArray::Constant(2, 2, i / 4.0);
    frames.push_back(frame);
  }
  ContactSheetOptions options;
  options.columns = 3;
  options.png.upscale = 2;
  options.separator_px = 1;
  options.separator_grey = 77;
  const std::string path = Path("sheet.png");
  WriteContactSheet(frames, path, options);
  const cv::Mat sheet = cv::imread(path, cv::IMREAD_UNCHANGED);
  // 3 cells of 4 px and 2 separators across, 2 rows of 4 px and 1 separator down.
  ASSERT_EQ(sheet.cols, 3 * 4 + 2);
  ASSERT_EQ(sheet.rows, 2 * 4 + 1);
  EXPECT_EQ(sheet.at<unsigned char>(0, 0), 0);    // frame 0
  EXPECT_EQ(sheet.at<unsigned char>(0, 4), 77);   // separator
  EXPECT_EQ(sheet.at<unsigned char>(0, 5), 64);   // frame 1
  EXPECT_EQ(sheet.at<unsigned char>(5, 5), 255);  // frame 4, second row
  EXPECT_EQ(sheet.at<unsigned char>(5, 10), 77);  // unused last cell
}

TEST_F(ImageIoTest, BadInputsAreRejected) {
  EXPECT_THROW(WriteContactSheet({}, Path("empty.png")), std::invalid_argument);
  Image small;
  small.pixels = ImageArray::Zero(2, 2);
  Image large;
  large.pixels = ImageArray::Zero(3, 3);
  EXPECT_THROW(WriteContactSheet({small, large}, Path("mixed.png")), std::invalid_argument);
  PngOptions bad;
  bad.upscale = 0;
  EXPECT_THROW(WritePng(small, Path("bad.png"), bad), std::invalid_argument);
  EXPECT_FALSE(fs::exists(folder_));
}

}  // namespace
}  // namespace srl::runtime
