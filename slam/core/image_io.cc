#include "slam/core/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <system_error>

#include <OpenImageIO/imageio.h>
#include <opencv2/imgproc.hpp>

#include "slam/core/error.h"
#include "slam/core/text_file.h"

namespace ptisim::slam {
namespace {

namespace fs = std::filesystem;

enum class Container { kPng, kTiff, kExr, kUnknown };

std::string Extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Container ContainerOf(const std::string& path) {
  const std::string ext = Extension(path);
  if (ext == ".png") return Container::kPng;
  if (ext == ".tif" || ext == ".tiff") return Container::kTiff;
  if (ext == ".exr") return Container::kExr;
  return Container::kUnknown;
}

// The table in image_io.h.
bool Holds(Container container, int type) {
  const bool integer = type == CV_8UC1 || type == CV_8UC3 || type == CV_16UC1;
  const bool floating = type == CV_32FC1 || type == CV_32FC3;
  switch (container) {
    case Container::kPng:
      return integer;
    case Container::kTiff:
      return integer || floating;
    case Container::kExr:
      return floating;
    case Container::kUnknown:
      break;
  }
  return false;
}

OIIO::TypeDesc OiioType(int depth) {
  switch (depth) {
    case CV_8U:
      return OIIO::TypeDesc::UINT8;
    case CV_16U:
      return OIIO::TypeDesc::UINT16;
    default:
      return OIIO::TypeDesc::FLOAT;
  }
}

InputLocation At(const std::string& path) {
  InputLocation where;
  where.file = path;
  return where;
}

// OpenImageIO keeps a per-thread error string; fetch (and clear) both.
std::string OiioErrors(const std::string& object_error) {
  std::string message = object_error;
  const std::string global = OIIO::geterror();
  if (!global.empty()) message += (message.empty() ? "" : "; ") + global;
  return message.empty() ? std::string("unknown OpenImageIO error") : message;
}

// A name next to `path` that no other writer (thread or process) uses.
std::string TemporaryPath(const std::string& path) {
  static std::atomic<uint64_t> counter{0};
  return path + ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
}

// Writes `image` (already checked against the extension) to `file`, in the
// format of `format_path`'s extension.
void WriteWithOiio(const std::string& format_path, const std::string& file,
                   const cv::Mat& image) {
  auto out = OIIO::ImageOutput::create(format_path);
  if (!out) throw InputError(At(format_path), "no image writer: " + OiioErrors(""));
  OIIO::ImageSpec spec(image.cols, image.rows, image.channels(), OiioType(image.depth()));
  const Container container = ContainerOf(format_path);
  if (container == Container::kExr || container == Container::kTiff) {
    spec.attribute("compression", "zip");  // lossless
  } else if (container == Container::kPng) {
    // Sequences write thousands of PNGs: zlib level 1 and a single row filter
    // (Sub; libpng's adaptive choice tries all five per row) cost a fraction
    // of the defaults for files about 10 % larger.
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 16);  // PNG_FILTER_SUB
  }
  if (!out->open(file, spec)) {
    throw InputError(At(format_path),
                     "cannot create the file: " + OiioErrors(out->geterror()));
  }
  const bool written = out->write_image(spec.format, image.data,
                                        static_cast<OIIO::stride_t>(image.elemSize()),
                                        static_cast<OIIO::stride_t>(image.step[0]));
  const bool closed = out->close();
  if (!written || !closed) {
    throw InputError(At(format_path),
                     "cannot write the image: " + OiioErrors(out->geterror()));
  }
}

}  // namespace

void WriteImage(const std::string& path, const cv::Mat& image) {
  if (image.empty()) throw InputError(At(path), "cannot write an empty image");
  const Container container = ContainerOf(path);
  if (container == Container::kUnknown) {
    throw InputError(At(path), "unsupported image extension '" + Extension(path) +
                                   "' (use .png, .tif, .tiff or .exr)");
  }
  if (!Holds(container, image.type())) {
    throw InputError(At(path), "a " + Extension(path) + " file cannot hold a " +
                                   cv::typeToString(image.type()) +
                                   " image (png: 8UC1 8UC3 16UC1; tiff: those and 32FC1 "
                                   "32FC3; exr: 32FC1 32FC3)");
  }
  const std::string temporary = TemporaryPath(path);
  std::error_code ignored;
  try {
    WriteWithOiio(path, temporary, image);
  } catch (...) {
    fs::remove(temporary, ignored);
    throw;
  }
  // rename(2) replaces the target atomically within one file system.
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    fs::remove(temporary, ignored);
    throw InputError(At(path),
                     "cannot move the written file into place: " + error.message());
  }
}

namespace {

// The depth ReadMode::kAsIs gives a file whose samples are `format`.
int FileDepth(const OIIO::TypeDesc& format) {
  if (format.basetype == OIIO::TypeDesc::UINT8) return CV_8U;
  if (format.basetype == OIIO::TypeDesc::UINT16) return CV_16U;
  return CV_32F;
}

std::string ShapeText(int width, int height, int depth) {
  const char* samples = depth == CV_8U ? "8-bit" : depth == CV_16U ? "16-bit" : "float";
  return std::to_string(width) + "x" + std::to_string(height) + " " + samples;
}

// Opens `path` and checks its header: a flat 2D image, of `expected` shape
// when given. OpenImageIO reads only the header here; pixels come later.
OIIO::ImageInput::unique_ptr OpenImage(const std::string& path,
                                       const ImageShape* expected) {
  std::error_code error;
  if (!fs::exists(path, error)) throw InputError(At(path), "no such image file");
  RequireRegularFile(path);  // a FIFO would block OpenImageIO's open() forever
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(At(path), "cannot read the image: " + OiioErrors(""));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1 || spec.nchannels < 1 ||
      spec.deep) {
    throw InputError(At(path), "not a flat 2D image");
  }
  const int depth = FileDepth(spec.format);
  if (expected != nullptr &&
      (spec.width != expected->width || spec.height != expected->height ||
       depth != expected->depth)) {
    InputLocation where = At(path);
    where.field = "size";
    throw InputError(where,
                     "the image is " + ShapeText(spec.width, spec.height, depth) +
                         "; expected " +
                         ShapeText(expected->width, expected->height, expected->depth) +
                         " (the camera's size and bit depth)");
  }
  if (spec.width > kMaxImageSidePx || spec.height > kMaxImageSidePx) {
    InputLocation where = At(path);
    where.field = "size";
    throw InputError(where, "the image is " + std::to_string(spec.width) + "x" +
                                std::to_string(spec.height) + " pixels; at most " +
                                std::to_string(kMaxImageSidePx) + " a side are read");
  }
  return in;
}

cv::Mat Decode(const std::string& path, ReadMode mode, const ImageShape* expected) {
  const OIIO::ImageInput::unique_ptr in = OpenImage(path, expected);
  const OIIO::ImageSpec& spec = in->spec();
  const int channels = spec.nchannels >= 3 ? 3 : 1;  // drops alpha
  const int depth = mode == ReadMode::kAsIs ? FileDepth(spec.format) : CV_8U;
  cv::Mat image(spec.height, spec.width, CV_MAKETYPE(depth, channels));
  if (!in->read_image(0, 0, 0, channels, OiioType(depth), image.data)) {
    throw InputError(At(path), "cannot read the image: " + OiioErrors(in->geterror()));
  }
  in->close();
  if (mode == ReadMode::kGray8 && channels == 3) {
    cv::cvtColor(image, image, cv::COLOR_RGB2GRAY);
  } else if (mode == ReadMode::kRgb8 && channels == 1) {
    cv::cvtColor(image, image, cv::COLOR_GRAY2RGB);
  }
  return image;
}

}  // namespace

cv::Mat ReadImage(const std::string& path, ReadMode mode) {
  return Decode(path, mode, nullptr);
}

cv::Mat ReadImage(const std::string& path, ReadMode mode, const ImageShape& expected) {
  return Decode(path, mode, &expected);
}

void WriteDepthPng16(const std::string& path, const cv::Mat& depth_m, double scale) {
  if (!(std::isfinite(scale) && scale > 0)) {
    throw InputError(At(path), "depth scale must be > 0, got " + std::to_string(scale));
  }
  if (depth_m.type() != CV_32FC1) {
    throw InputError(At(path), "depth must be CV_32FC1 metres, got " +
                                   cv::typeToString(depth_m.type()));
  }
  if (ContainerOf(path) != Container::kPng) {
    throw InputError(At(path), "a 16-bit depth image must be a .png");
  }
  cv::Mat value(depth_m.size(), CV_16UC1);
  for (int y = 0; y < depth_m.rows; ++y) {
    const float* d = depth_m.ptr<float>(y);
    uint16_t* v = value.ptr<uint16_t>(y);
    for (int x = 0; x < depth_m.cols; ++x) {
      const double scaled = d[x] * scale;  // NaN fails both comparisons
      v[x] = scaled > 0.0 && scaled < 65535.5 ? static_cast<uint16_t>(std::lround(scaled))
                                              : 0;
    }
  }
  WriteImage(path, value);
}

cv::Mat ReadDepthPng16(const std::string& path, double scale) {
  if (!(std::isfinite(scale) && scale > 0)) {
    throw InputError(At(path), "depth scale must be > 0, got " + std::to_string(scale));
  }
  const cv::Mat value = ReadImage(path, ReadMode::kAsIs);
  if (value.type() != CV_16UC1) {
    throw InputError(At(path), "not a 16-bit single-channel depth image (reads as " +
                                   cv::typeToString(value.type()) + ")");
  }
  cv::Mat depth_m(value.size(), CV_32FC1);
  for (int y = 0; y < value.rows; ++y) {
    const uint16_t* v = value.ptr<uint16_t>(y);
    float* d = depth_m.ptr<float>(y);
    for (int x = 0; x < value.cols; ++x) {
      d[x] = v[x] == 0 ? std::numeric_limits<float>::infinity()
                       : static_cast<float>(v[x] / scale);
    }
  }
  return depth_m;
}

}  // namespace ptisim::slam
