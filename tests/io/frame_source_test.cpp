// Tests of the frame sources on images written into a temporary folder.
#include "io/frame_source.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <string>

#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

namespace fs = std::filesystem;

class FrameSourceTest : public ::testing::Test {
 protected:
  // Writes a grey image whose every pixel is `value`, so the frame order can be read back.
  std::string write_image(const fs::path& dir, const std::string& name, int value,
                          int channels = 1) {
    fs::create_directories(dir);
    cv::Mat img(8, 12, channels == 1 ? CV_8UC1 : CV_8UC3, cv::Scalar::all(value));
    const fs::path p = dir / name;
    EXPECT_TRUE(cv::imwrite(p.string(), img));
    return p.string();
  }

  static std::vector<int> read_values(FrameSource& src) {
    std::vector<int> values;
    Frame f;
    while (src.next(f)) {
      EXPECT_EQ(f.index, values.size());
      values.push_back(f.image.ptr<unsigned char>(0)[0]);
    }
    return values;
  }

  // A fresh folder per test, named after it, removed when the test ends.
  test::TempDir tmp_{std::string("ratslam_frame_source_test_") +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name()};
  fs::path root_ = tmp_.path();
};

TEST_F(FrameSourceTest, FoldersAreConcatenatedInOrderAndSortedByName) {
  const fs::path a = root_ / "b_first";
  const fs::path b = root_ / "a_second";
  write_image(a, "img_002.png", 12);
  write_image(a, "img_000.png", 10);
  write_image(a, "img_001.PNG", 11);  // upper-case extension
  write_image(b, "x_1.jpg", 21);      // JPEG is lossy, but a flat image survives exactly
  write_image(b, "x_0.bmp", 20);
  std::ofstream(a / "notes.txt") << "not an image";
  fs::create_directories(a / "subdir.png");  // a folder, not an image

  auto src = open_image_folders({a.string(), b.string()});
  EXPECT_EQ(src->size(), 5);
  EXPECT_EQ(read_values(*src), (std::vector<int>{10, 11, 12, 20, 21}));
  Frame f;
  EXPECT_FALSE(src->next(f));  // stays at the end
}

TEST_F(FrameSourceTest, UnpaddedFrameNumbersAreInNumericOrder) {
  // RTAB-Map's samples are 1.jpg ... 84.jpg: byte order would put 10.jpg before 2.jpg.
  const fs::path d = root_ / "samples";
  write_image(d, "10.png", 110);
  write_image(d, "2.png", 102);
  write_image(d, "1.png", 101);
  auto src = open_image_folders({d.string()});
  EXPECT_EQ(read_values(*src), (std::vector<int>{101, 102, 110}));
}

TEST_F(FrameSourceTest, FrameNameIsThePathAndChannelsArePreserved) {
  const fs::path d = root_ / "imgs";
  const std::string grey = write_image(d, "a.png", 50, 1);
  const std::string colour = write_image(d, "b.png", 60, 3);
  auto src = open_image_folders({d.string()});
  Frame f;
  ASSERT_TRUE(src->next(f));
  EXPECT_EQ(f.name, grey);
  EXPECT_EQ(f.image.type(), CV_8UC1);
  ASSERT_TRUE(src->next(f));
  EXPECT_EQ(f.name, colour);
  EXPECT_EQ(f.image.type(), CV_8UC3);
  EXPECT_EQ(f.image.cols, 12);
  EXPECT_EQ(f.image.rows, 8);
}

TEST_F(FrameSourceTest, SixteenBitImageIsReducedToEightBit) {
  const fs::path d = root_ / "deep";
  fs::create_directories(d);
  cv::Mat img(4, 4, CV_16UC1, cv::Scalar(256 * 40));
  ASSERT_TRUE(cv::imwrite((d / "a.png").string(), img));
  auto src = open_image_folders({d.string()});
  Frame f;
  ASSERT_TRUE(src->next(f));
  EXPECT_EQ(f.image.depth(), CV_8U);
}

TEST_F(FrameSourceTest, CorruptImageNamesTheFile) {
  const fs::path d = root_ / "corrupt";
  write_image(d, "a.png", 1);
  const fs::path bad = d / "b.png";
  {
    std::ofstream out(bad, std::ios::binary);
    std::mt19937 rng(3);
    for (int i = 0; i < 500; ++i) out.put(static_cast<char>(rng() & 0xff));
  }
  auto src = open_image_folders({d.string()});
  EXPECT_EQ(src->size(), 2);
  Frame f;
  ASSERT_TRUE(src->next(f));
  EXPECT_ERROR_MENTIONING(InputError, src->next(f), bad.string());
}

TEST_F(FrameSourceTest, MissingFolderNotAFolderAndEmptyFolder) {
  const std::string missing = (root_ / "nope").string();
  EXPECT_ERROR_MENTIONING(InputError, open_image_folders({missing}), missing);

  const fs::path file = root_ / "file.png";
  write_image(root_, "file.png", 1);
  EXPECT_ERROR_MENTIONING(InputError, open_image_folders({file.string()}), file.string());

  const fs::path empty = root_ / "empty";
  fs::create_directories(empty);
  std::ofstream(empty / "readme.txt") << "no images here";
  EXPECT_ERROR_MENTIONING(InputError, open_image_folders({empty.string()}), empty.string());

  // The second folder is checked too, before any frame is read.
  const fs::path good = root_ / "good";
  write_image(good, "a.png", 1);
  EXPECT_ERROR_MENTIONING(InputError, open_image_folders({good.string(), missing}), missing);

  EXPECT_THROW(open_image_folders({}), InputError);
}

TEST_F(FrameSourceTest, ImageListWithRelativePathsCommentsAndCrlf) {
  const fs::path d = root_ / "list";
  write_image(d / "frames", "f1.png", 31);
  write_image(d / "frames", "f0.png", 30);
  const std::string absolute = write_image(root_ / "elsewhere", "g.png", 40);
  const fs::path list = d / "images.txt";
  {
    std::ofstream out(list, std::ios::binary);
    out << "# frames in playback order\r\n"
        << "frames/f1.png\r\n"
        << "\r\n"
        << "   \t\r\n"
        << "  frames/f0.png  \r\n"
        << absolute << "\n";
  }
  auto src = open_image_list(list.string());
  EXPECT_EQ(src->size(), 3);
  Frame f;
  ASSERT_TRUE(src->next(f));
  EXPECT_EQ(f.image.ptr<unsigned char>(0)[0], 31);
  EXPECT_EQ(fs::path(f.name), d / "frames" / "f1.png");
  ASSERT_TRUE(src->next(f));
  EXPECT_EQ(f.image.ptr<unsigned char>(0)[0], 30);
  ASSERT_TRUE(src->next(f));
  EXPECT_EQ(f.image.ptr<unsigned char>(0)[0], 40);
  EXPECT_FALSE(src->next(f));
}

TEST_F(FrameSourceTest, ImageListErrors) {
  const std::string missing_list = (root_ / "missing.txt").string();
  EXPECT_ERROR_MENTIONING(InputError, open_image_list(missing_list), missing_list);

  write_image(root_, "ok.png", 1);
  const fs::path list = root_ / "list.txt";
  std::ofstream(list) << "ok.png\n\nmissing_frame.png\n";
  EXPECT_ERROR_MENTIONING(InputError, open_image_list(list.string()), {"missing_frame.png", ":3"});

  const fs::path empty_list = root_ / "empty.txt";
  std::ofstream(empty_list) << "# nothing\n\n";
  EXPECT_ERROR_MENTIONING(InputError, open_image_list(empty_list.string()), empty_list.string());
}

TEST_F(FrameSourceTest, VideoErrorsAndSize) {
  const std::string missing = (root_ / "none.avi").string();
  EXPECT_ERROR_MENTIONING(InputError, open_video(missing), missing);
  const fs::path junk = root_ / "junk.avi";
  std::ofstream(junk) << "this is not a video";
  EXPECT_ERROR_MENTIONING(InputError, open_video(junk.string()), junk.string());
}

TEST_F(FrameSourceTest, VideoFramesWhenAnEncoderIsAvailable) {
  const fs::path path = root_ / "clip.avi";
  {
    cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(32, 16));
    if (!writer.isOpened()) GTEST_SKIP() << "no MJPG video writer in this OpenCV build";
    for (int i = 0; i < 5; ++i) writer.write(cv::Mat(16, 32, CV_8UC3, cv::Scalar::all(40 * i)));
  }
  std::unique_ptr<FrameSource> src;
  try {
    src = open_video(path.string());
  } catch (const InputError&) {
    GTEST_SKIP() << "no video decoder in this OpenCV build";
  }
  EXPECT_EQ(src->size(), -1);
  Frame f;
  int n = 0;
  while (src->next(f)) {
    EXPECT_EQ(f.index, static_cast<std::size_t>(n));
    EXPECT_EQ(f.name, "video:" + std::to_string(n));
    EXPECT_EQ(f.image.cols, 32);
    ++n;
  }
  EXPECT_EQ(n, 5);
}

}  // namespace
}  // namespace ratslam

TEST(NaturalLess, ComparesDigitRunsAsNumbers) {
  using ratslam::natural_less;
  EXPECT_TRUE(natural_less("2.jpg", "10.jpg"));
  EXPECT_FALSE(natural_less("10.jpg", "2.jpg"));
  EXPECT_TRUE(natural_less("Image009.jpg", "Image010.jpg"));
  EXPECT_TRUE(natural_less("a1b2", "a1b10"));
  EXPECT_TRUE(natural_less("frame", "frame1"));
  EXPECT_FALSE(natural_less("x.jpg", "x.jpg"));
  EXPECT_TRUE(natural_less("1.jpg", "01.jpg"));  // same value: fewer leading zeros first
  EXPECT_FALSE(natural_less("01.jpg", "1.jpg"));
  EXPECT_TRUE(natural_less("img2", "img2a"));
  EXPECT_TRUE(natural_less("99999999999999999999999.png", "100000000000000000000000.png"));
}
