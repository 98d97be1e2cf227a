#include "eval/eval_frames.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam::eval {
namespace {

TEST(ListEvalFrames, FoldersInOrderNaturalOrderWithin) {
  test::TempDir dir;
  for (const char* folder : {"first", "second"}) {
    std::filesystem::create_directories(dir.path() / folder);
    for (int i : {10, 2, 1})
      cv::imwrite((dir.path() / folder / (std::to_string(i) + ".png")).string(),
                  cv::Mat(4, 4, CV_8UC1, cv::Scalar(i)));
  }
  std::ofstream(dir.str("first/notes.txt")) << "not an image";
  const auto frames = list_eval_frames({dir.str("first"), dir.str("second") + "/"});
  ASSERT_EQ(frames.size(), 6u);
  EXPECT_EQ(frames[0].origin.file, "1.png");
  EXPECT_EQ(frames[1].origin.file, "2.png");
  EXPECT_EQ(frames[2].origin.file, "10.png");
  EXPECT_EQ(frames[3].origin.segment, 1u);
  EXPECT_EQ(frames[3].origin.folder, "second");

  // Perturbation only from traversal 1 on.
  auto source = open_eval_frames(frames, parse_perturbation("brightness:offset=5"), 1);
  EXPECT_EQ(source->size(), 6);
  Frame f;
  std::vector<int> values;
  while (source->next(f)) values.push_back(f.image.at<uchar>(0, 0));
  EXPECT_EQ(values, (std::vector<int>{1, 2, 10, 6, 7, 15}));
  EXPECT_EQ(f.segment, 1u);
  EXPECT_EQ(f.index, 5u);
}

TEST(ListEvalFrames, MissingOrEmptyFolderIsNamed) {
  test::TempDir dir;
  EXPECT_ERROR_MENTIONING(InputError, list_eval_frames({dir.str("nope")}), "nope");
  std::filesystem::create_directories(dir.path() / "empty");
  EXPECT_ERROR_MENTIONING(InputError, list_eval_frames({dir.str("empty")}), "no images");
}

}  // namespace
}  // namespace ratslam::eval
