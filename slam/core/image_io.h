#pragma once
// Image files for the simulator's outputs and SLAM's inputs, through
// OpenImageIO (kept in image_io.cc). Colour images are RGB in channel order
// 0, 1, 2 both in memory and on disk: unlike cv::imwrite/cv::imread, nothing
// is swapped to BGR. Failures with a file throw slam::InputError naming it.
//
// Types by extension (case-insensitive):
//   .png          CV_8UC1, CV_8UC3, CV_16UC1   (lossless)
//   .tif / .tiff  CV_8UC1, CV_8UC3, CV_16UC1, CV_32FC1, CV_32FC3
//   .exr          CV_32FC1, CV_32FC3           (32-bit FLOAT, never HALF; zip)

#include <string>

#include <opencv2/core.hpp>

namespace ptisim::slam {

// Largest width or height of an image ReadImage decodes, pixels; the header
// is read first, so a larger one is refused before its pixels are allocated.
inline constexpr int kMaxImageSidePx = 16384;

// What ReadImage returns.
enum class ReadMode {
  kAsIs,   // the file's own depth and channels (alpha dropped): 8U, 16U or 32F, C1 or C3
  kGray8,  // CV_8UC1; colour becomes Rec.601 luma (as cv::COLOR_RGB2GRAY)
  kRgb8,   // CV_8UC3 in RGB order; grey is replicated
};

// Writes `image` to `path`, the format chosen by the extension (table above).
// Atomic: the data goes to a temporary file in the same folder that is then
// renamed over `path`, so a crash mid-write never leaves a truncated file
// under the final name (no fsync: a power cut may still lose the new file).
// Throws InputError naming the path when the extension cannot hold the type
// (e.g. float to .png), the type is unsupported, or writing fails.
void WriteImage(const std::string& path, const cv::Mat& image);

// Reads an image file (any format OpenImageIO knows, by content). 8-bit
// files give CV_8U, 16-bit CV_16U, anything else (half, float, 32-bit int)
// CV_32F; 1-2 channels give C1, 3-4 give C3 (alpha dropped). For kGray8 /
// kRgb8, 16-bit and float values convert by OpenImageIO's rule (full range or
// [0, 1] -> [0, 255], clamped, no transfer curve). Throws InputError naming the
// file when it is missing or unreadable.
cv::Mat ReadImage(const std::string& path, ReadMode mode = ReadMode::kAsIs);

// The size and sample depth an image file must have.
struct ImageShape {
  int width = 0;   // pixels
  int height = 0;  // pixels
  int depth =
      CV_8U;  // the file's own samples, as kAsIs reads them: CV_8U, CV_16U, CV_32F
};

// ReadImage for a file that must have `expected` shape (a sequence's frames
// and masks: the camera's size, 8-bit): checked from the file's header, so a
// wrong or huge image is refused with InputError before any pixel is decoded.
cv::Mat ReadImage(const std::string& path, ReadMode mode, const ImageShape& expected);

// Writes metric depth (CV_32FC1, metres) as a 16-bit PNG in the TUM RGB-D
// convention: value = round(depth_m * scale). 0 marks invalid: NaN, +-inf,
// depth <= 0, or depth_m * scale beyond 65535 (13.1 m at the TUM scale 5000;
// pass scale 1000 for millimetres up to 65.5 m). Atomic like WriteImage.
void WriteDepthPng16(const std::string& path, const cv::Mat& depth_m,
                     double scale = 5000.0);

// Reads a 16-bit depth PNG back to CV_32FC1 metres (value / scale); 0 becomes
// +inf, as the renderer writes sky, so callers test std::isfinite. Throws
// InputError when the file is missing, unreadable or not 16-bit single channel.
cv::Mat ReadDepthPng16(const std::string& path, double scale = 5000.0);

}  // namespace ptisim::slam
