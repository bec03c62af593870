#include "slam/core/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "slam/core/error.h"
#include "slam/core/random.h"
#include "tests/testing/expect_input_error.h"

namespace ptisim::slam {
namespace {

namespace fs = std::filesystem;

// A fresh empty folder per test, removed afterwards.
class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("ptisim_image_io_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

// Random bytes covering the whole range of the type, with NaN-free floats
// spanning many magnitudes (to catch any HALF or lossy path).
cv::Mat RandomImage(int type, uint64_t seed) {
  cv::Mat m(37, 53, type);  // odd sizes catch stride mistakes
  Rng rng(seed);
  if (m.depth() == CV_32F) {
    float* p = m.ptr<float>();
    for (size_t i = 0; i < m.total() * m.channels(); ++i) {
      p[i] =
          static_cast<float>((rng.Uniform() - 0.3) * std::pow(10.0, rng.Uniform(-6, 6)));
    }
  } else {
    uint8_t* p = m.ptr<uint8_t>();
    for (size_t i = 0; i < m.total() * m.elemSize(); ++i) {
      p[i] = static_cast<uint8_t>(rng.UniformInt(0, 255));
    }
  }
  return m;
}

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

TEST_F(ImageIo, RoundTripsEveryTypeBitExactly) {
  struct Case {
    int type;
    const char* name;
  };
  const std::vector<Case> cases = {
      {CV_8UC1, "a.png"},  {CV_8UC3, "b.png"},     {CV_16UC1, "c.png"},
      {CV_8UC1, "d.tif"},  {CV_8UC3, "e.tiff"},    {CV_16UC1, "f.tif"},
      {CV_32FC1, "g.tif"}, {CV_32FC3, "h.tif"},    {CV_32FC1, "i.exr"},
      {CV_32FC3, "j.exr"}, {CV_8UC3, "UPPER.PNG"},
  };
  uint64_t seed = 1;
  for (const Case& c : cases) {
    const cv::Mat image = RandomImage(c.type, seed++);
    WriteImage(Path(c.name), image);
    const cv::Mat back = ReadImage(Path(c.name));
    EXPECT_TRUE(SameBytes(image, back))
        << c.name << ": wrote " << cv::typeToString(c.type) << ", read "
        << cv::typeToString(back.type());
  }
}

TEST_F(ImageIo, KeepsRgbChannelOrder) {
  const cv::Mat red(8, 8, CV_8UC3, cv::Scalar(255, 0, 0));  // channel 0 = R
  WriteImage(Path("red.png"), red);
  const cv::Vec3b px = ReadImage(Path("red.png")).at<cv::Vec3b>(3, 3);
  EXPECT_EQ(px, cv::Vec3b(255, 0, 0));
  EXPECT_EQ(ReadImage(Path("red.png"), ReadMode::kRgb8).at<cv::Vec3b>(0, 0),
            cv::Vec3b(255, 0, 0));
  // Rec.601 luma of pure red: 0.299 * 255.
  EXPECT_EQ(ReadImage(Path("red.png"), ReadMode::kGray8).at<uint8_t>(0, 0), 76);
}

TEST_F(ImageIo, ConvertsOnReadWhenAsked) {
  const cv::Mat gray(4, 6, CV_8UC1, cv::Scalar(200));
  WriteImage(Path("g.png"), gray);
  const cv::Mat rgb = ReadImage(Path("g.png"), ReadMode::kRgb8);
  ASSERT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(rgb.at<cv::Vec3b>(1, 1), cv::Vec3b(200, 200, 200));

  const cv::Mat wide(4, 6, CV_16UC1, cv::Scalar(65535));
  WriteImage(Path("w.png"), wide);
  const cv::Mat narrow = ReadImage(Path("w.png"), ReadMode::kGray8);
  ASSERT_EQ(narrow.type(), CV_8UC1);
  EXPECT_EQ(narrow.at<uint8_t>(2, 2), 255);
}

TEST_F(ImageIo, WritesRegionsOfLargerImages) {
  const cv::Mat big = RandomImage(CV_8UC3, 9);
  const cv::Mat roi = big(cv::Rect(3, 5, 20, 11));  // not continuous
  ASSERT_FALSE(roi.isContinuous());
  WriteImage(Path("roi.png"), roi);
  EXPECT_TRUE(SameBytes(roi, ReadImage(Path("roi.png"))));
}

TEST_F(ImageIo, DepthPng16RoundTripsWithinOneStep) {
  const double scale = 5000.0;
  cv::Mat depth(30, 40, CV_32FC1);
  Rng rng(3);
  for (int y = 0; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) depth.at<float>(y, x) = rng.Uniform(0.01, 13.0);
  }
  const float inf = std::numeric_limits<float>::infinity();
  depth.at<float>(0, 0) = inf;                                      // sky
  depth.at<float>(0, 1) = std::numeric_limits<float>::quiet_NaN();  // invalid
  depth.at<float>(0, 2) = -1.0f;                                    // behind
  depth.at<float>(0, 3) = 20.0f;                                    // beyond 13.1 m
  depth.at<float>(0, 4) = 0.0f;
  WriteDepthPng16(Path("depth.png"), depth, scale);

  const cv::Mat raw = ReadImage(Path("depth.png"));
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<uint16_t>(1, 1),
            static_cast<uint16_t>(std::lround(depth.at<float>(1, 1) * scale)));

  const cv::Mat back = ReadDepthPng16(Path("depth.png"), scale);
  ASSERT_EQ(back.type(), CV_32FC1);
  for (int x = 0; x < 5; ++x) {
    EXPECT_EQ(raw.at<uint16_t>(0, x), 0) << x;
    EXPECT_EQ(back.at<float>(0, x), inf) << x;
  }
  double worst = 0.0;
  for (int y = 1; y < depth.rows; ++y) {
    for (int x = 0; x < depth.cols; ++x) {
      worst =
          std::max(worst, std::abs(double(back.at<float>(y, x)) - depth.at<float>(y, x)));
    }
  }
  EXPECT_LE(worst, 0.5 / scale + 1e-6);

  // Millimetres reach the distances of a tower inspection.
  cv::Mat far(2, 2, CV_32FC1, cv::Scalar(42.123f));
  WriteDepthPng16(Path("far.png"), far, 1000.0);
  EXPECT_NEAR(ReadDepthPng16(Path("far.png"), 1000.0).at<float>(1, 1), 42.123,
              0.5e-3 + 1e-6);
}

TEST_F(ImageIo, RejectsTypesTheExtensionCannotHold) {
  const cv::Mat f(4, 4, CV_32FC1, cv::Scalar(0.5));
  EXPECT_THROW(WriteImage(Path("f.png"), f), InputError);
  EXPECT_THROW(WriteImage(Path("u8.exr"), cv::Mat(4, 4, CV_8UC1, cv::Scalar(1))),
               InputError);
  EXPECT_THROW(WriteImage(Path("f.jpg"), f), InputError);
  EXPECT_THROW(WriteImage(Path("noext"), f), InputError);
  EXPECT_THROW(WriteImage(Path("d.tif"), cv::Mat(4, 4, CV_64FC1, cv::Scalar(1))),
               InputError);
  EXPECT_THROW(WriteImage(Path("e.png"), cv::Mat()), InputError);
  EXPECT_THROW(WriteDepthPng16(Path("d.exr"), f), InputError);
  EXPECT_THROW(WriteDepthPng16(Path("d.png"), cv::Mat(4, 4, CV_16UC1)), InputError);
  try {
    WriteImage(Path("f.png"), f);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(Path("f.png")), std::string::npos) << e.what();
  }
  EXPECT_TRUE(Files().empty());  // nothing half-written
}

TEST_F(ImageIo, MissingOrBrokenFilesThrowNamingThePath) {
  const std::string missing = Path("no_such_image.png");
  try {
    ReadImage(missing);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadDepthPng16(missing), InputError);

  const std::string broken = Path("broken.png");
  std::ofstream(broken) << "\x89PNG\r\n\x1a\n but then not a png at all";
  try {
    ReadImage(broken);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(broken), std::string::npos) << e.what();
  }

  // A truncated real file.
  WriteImage(Path("whole.png"), RandomImage(CV_8UC3, 4));
  const auto size = fs::file_size(Path("whole.png"));
  fs::resize_file(Path("whole.png"), size / 2);
  EXPECT_THROW(ReadImage(Path("whole.png")), InputError);

  // An 8-bit image is not a depth image.
  WriteImage(Path("gray.png"), cv::Mat(3, 3, CV_8UC1, cv::Scalar(7)));
  EXPECT_THROW(ReadDepthPng16(Path("gray.png")), InputError);

  // A folder that does not exist.
  const std::string nowhere = Path("no/such/folder/x.png");
  try {
    WriteImage(nowhere, cv::Mat(3, 3, CV_8UC1, cv::Scalar(7)));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(nowhere), std::string::npos) << e.what();
  }
}

TEST_F(ImageIo, LeavesNoTemporaryFileAndReplacesAtomically) {
  WriteImage(Path("frame.png"), cv::Mat(5, 5, CV_8UC1, cv::Scalar(1)));
  WriteImage(Path("frame.png"), cv::Mat(5, 5, CV_8UC1, cv::Scalar(2)));  // overwrite
  WriteImage(Path("depth.exr"), cv::Mat(5, 5, CV_32FC1, cv::Scalar(2.5)));
  WriteDepthPng16(Path("depth.png"), cv::Mat(5, 5, CV_32FC1, cv::Scalar(2.5)));
  EXPECT_EQ(Files(), (std::vector<std::string>{"depth.exr", "depth.png", "frame.png"}));
  EXPECT_EQ(ReadImage(Path("frame.png")).at<uint8_t>(4, 4), 2);
}

TEST_F(ImageIo, ExpectedShapeIsCheckedFromTheHeader) {
  WriteImage(Path("frame.png"), cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  const cv::Mat gray = ReadImage(Path("frame.png"), ReadMode::kGray8, {64, 48, CV_8U});
  EXPECT_EQ(gray.type(), CV_8UC1);
  EXPECT_EQ(gray.size(), cv::Size(64, 48));
  testing::ExpectInputError(
      [&] {
        ReadImage(Path("frame.png"), ReadMode::kGray8, {32, 24, CV_8U});
      },
      {Path("frame.png"), "field 'size'", "is 64x48 8-bit", "expected 32x24 8-bit"});
  WriteImage(Path("deep.png"), cv::Mat(48, 64, CV_16UC1, cv::Scalar(300)));
  testing::ExpectInputError(
      [&] {
        ReadImage(Path("deep.png"), ReadMode::kGray8, {64, 48, CV_8U});
      },
      {"is 64x48 16-bit", "expected 64x48 8-bit"});
  // A PNG whose header claims 20000x20000 grey and whose pixels are missing:
  // without the header check, 400 MB were allocated before the decode failed.
  const char kHugeHeader[] =
      "\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x4e\x20\0\0\x4e\x20\x08\0\0\0\0\xc6"
      "\x1b\x19\xe5\0\0\0\x0bIDAT\x78\x9c\x63\x60\x80\0\0\0\x08\0\x01\xb7\x58\x73"
      "\x95\0\0\0\0IEND\xae\x42\x60\x82";
  std::ofstream(Path("huge.png"), std::ios::binary)
      .write(kHugeHeader, sizeof(kHugeHeader) - 1);
  testing::ExpectInputError(
      [&] {
        ReadImage(Path("huge.png"), ReadMode::kGray8, {640, 480, CV_8U});
      },
      {"is 20000x20000 8-bit", "expected 640x480 8-bit"});
  // Without an expected shape (vocabulary training), the side is bounded.
  testing::ExpectInputError([&] { ReadImage(Path("huge.png")); },
                            {"field 'size'", "20000x20000 pixels; at most 16384 a side"});
}

TEST_F(ImageIo, RefusesFoldersAndDevices) {
  fs::create_directories(Path("frame.png"));
  testing::ExpectInputError([&] { ReadImage(Path("frame.png")); },
                            {Path("frame.png"), "a folder"});
  testing::ExpectInputError([&] { ReadImage("/dev/zero"); }, {"/dev/zero", "a device"});
}

}  // namespace
}  // namespace ptisim::slam
