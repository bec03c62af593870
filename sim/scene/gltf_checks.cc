#include "sim/scene/gltf_checks.h"

#include <algorithm>
#include <cstring>
#include <filesystem>

#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include "sim/scene/gltf_common.h"
#include "slam/core/error.h"
#include "slam/core/text_file.h"

namespace ptisim::sim::gltf {
namespace {

namespace fs = std::filesystem;

// tinygltf 2.7's dlib::urldecode: '+' is a blank, "%XY" a byte (a non-hex
// digit counting as 0), a '%' without two characters after it stays.
std::string UrlDecode(const std::string& s) {
  const auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return 0;
  };
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%' && i + 2 < s.size()) {
      out += static_cast<char>(hex(s[i + 1]) << 4 | hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// Refuses one buffer or image URI (field `field`) that leaves `folder`.
void CheckUri(const std::string& uri, const std::string& field, const std::string& folder,
              const std::string& path) {
  // Embedded bytes open no file; neither does "" (a GLB's BIN chunk).
  if (uri.empty() || uri.rfind("data:", 0) == 0) return;
  const std::string decoded = UrlDecode(uri);
  if (fs::path(decoded).is_absolute()) {
    Fail(path, field,
         "URI '" + uri +
             "' is an absolute path; give a path relative to the model's folder");
  }
  const fs::path file = fs::path(folder) / decoded;
  if (!InsideFolder(file.string(), folder)) {
    std::error_code ec;
    Fail(path, field,
         "URI '" + uri + "' resolves to " + fs::weakly_canonical(file, ec).string() +
             ", outside the model's folder " + folder +
             "; keep buffers and images in the model's folder");
  }
  try {
    slam::RequireRegularFile(file.string());  // a FIFO would block tinygltf's open()
  } catch (const slam::InputError& e) {
    Fail(path, field, "URI '" + uri + "': " + e.what());
  }
}

}  // namespace

void CheckJsonDepth(const char* json, size_t size, const std::string& path) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < size; ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character, '"' or '\\' included, never ends the string
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) {
        Fail(path, "",
             "JSON arrays and objects nest deeper than " + std::to_string(kMaxJsonDepth) +
                 " levels (at byte " + std::to_string(i) +
                 "); flatten the extras or extensions");
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

void CheckUris(const char* json, size_t size, const std::string& folder,
               const std::string& path) {
  // Malformed JSON is left to tinygltf, which reports it.
  const nlohmann::json root = nlohmann::json::parse(json, json + size, nullptr, false);
  if (!root.is_object()) return;
  for (const char* list : {"buffers", "images"}) {
    const auto it = root.find(list);
    if (it == root.end() || !it->is_array()) continue;
    for (size_t i = 0; i < it->size(); ++i) {
      const nlohmann::json& item = (*it)[i];
      if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string())
        continue;
      CheckUri(item["uri"].get<std::string>(),
               std::string(list) + "[" + std::to_string(i) + "].uri", folder, path);
    }
  }
}

bool InsideFolder(const std::string& file, const std::string& folder) {
  std::error_code ec;
  fs::path root = fs::weakly_canonical(fs::absolute(folder, ec), ec);
  if (ec) return false;
  const fs::path target = fs::weakly_canonical(fs::absolute(file, ec), ec);
  if (ec) return false;
  if (root.filename().empty()) root = root.parent_path();  // a trailing '/'
  // Component by component: /models_old is not inside /models.
  return std::mismatch(root.begin(), root.end(), target.begin(), target.end()).first ==
         root.end();
}

std::optional<ImageHeader> ReadImageHeader(const unsigned char* b, size_t size) {
  const auto u16 = [b](size_t at) {
    return static_cast<uint32_t>(b[at] << 8 | b[at + 1]);
  };
  const auto u32 = [&](size_t at) { return u16(at) << 16 | u16(at + 2); };
  // PNG: the signature, then IHDR (width, height, bit depth).
  if (size >= 25 && std::memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0 &&
      std::memcmp(b + 12, "IHDR", 4) == 0) {
    return ImageHeader{u32(16), u32(20), b[24] == 16 ? 2 : 1};
  }
  // JPEG: segments after SOI up to the first start of frame (SOF0..SOF15
  // except DHT C4, JPG C8 and DAC CC): precision, height, width.
  if (size < 4 || b[0] != 0xFF || b[1] != 0xD8) return std::nullopt;
  for (size_t at = 2; at + 4 <= size;) {
    if (b[at] != 0xFF) return std::nullopt;
    const unsigned char marker = b[at + 1];
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      at += 2;
      continue;
    }
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 &&
                     marker != 0xC8 && marker != 0xCC;
    if (sof && at + 9 <= size)
      return ImageHeader{u16(at + 7), u16(at + 5), b[at + 4] > 8 ? 2 : 1};
    if (sof || marker == 0xD9 || marker == 0xDA) return std::nullopt;
    at += 2 + u16(at + 2);
  }
  return std::nullopt;
}

std::string PngChunkRefusal(const unsigned char* b, size_t size) {
  if (size < 8 || std::memcmp(b, "\x89PNG\r\n\x1a\n", 8) != 0) return "";
  // A chunk: length (4 bytes, big-endian), type (4), data, CRC (4).
  for (size_t at = 8; at + 8 <= size;) {
    const uint64_t length = uint64_t{b[at]} << 24 | uint64_t{b[at + 1]} << 16 |
                            uint64_t{b[at + 2]} << 8 | b[at + 3];
    const std::string type(reinterpret_cast<const char*>(b + at + 4), 4);
    const size_t left = size - at - 8;  // after the length and type
    if (length + 4 > left) {
      return "PNG chunk '" + type + "' at byte " + std::to_string(at) + " claims " +
             std::to_string(length) + " bytes of data and a CRC, but only " +
             std::to_string(left) + " bytes follow: the image is truncated or corrupt";
    }
    if (type == "IEND") return "";
    at += 12 + length;
  }
  return "the PNG ends before its IEND chunk: the image is truncated";
}

std::string TextureRefusal(const std::optional<ImageHeader>& header,
                           uint64_t* texture_bytes) {
  if (!header) return "not a PNG or JPEG image (glTF 2.0 allows only those)";
  if (header->width > kMaxTextureSidePx || header->height > kMaxTextureSidePx) {
    return std::to_string(header->width) + "x" + std::to_string(header->height) +
           " pixels; textures may have at most " + std::to_string(kMaxTextureSidePx) +
           " pixels a side";
  }
  *texture_bytes += TextureBytes(*header);
  if (*texture_bytes > kMaxTextureBytes) {
    return "the scene's textures would take about " +
           std::to_string(*texture_bytes >> 20) + " MiB; at most " +
           std::to_string(kMaxTextureBytes >> 20) + " MiB are allowed";
  }
  return "";
}

uint64_t TextureBytes(const ImageHeader& header) {
  // tinygltf decodes to RGBA; the scene keeps sRGB bytes (3) and mips (4/3 x 3,
  // level 0 a copy).
  return uint64_t{header.width} * header.height * (4 * header.bytes_per_sample + 7);
}

LoadGuard::LoadGuard(tinygltf::TinyGLTF* loader, const std::string& folder,
                     uint64_t texture_bytes)
    : folder_(folder), texture_bytes_(texture_bytes) {
  loader->SetFsCallbacks(tinygltf::FsCallbacks{FileExists, tinygltf::ExpandFilePath,
                                               ReadWholeFile, tinygltf::WriteWholeFile,
                                               this});
  loader->SetImageLoader(LoadImage, this);
}

bool LoadGuard::FileExists(const std::string& file, void* guard) {
  std::error_code ec;
  return fs::is_regular_file(file, ec) &&
         InsideFolder(file, static_cast<const LoadGuard*>(guard)->folder_);
}

bool LoadGuard::ReadWholeFile(std::vector<unsigned char>* out, std::string* err,
                              const std::string& file, void* guard) {
  if (!FileExists(file, guard)) {
    if (err)
      *err += "refused to read " + file + ": not a regular file in the model's folder\n";
    return false;
  }
  return tinygltf::ReadWholeFile(out, err, file, nullptr);
}

bool LoadGuard::LoadImage(tinygltf::Image* image, int index, std::string* err,
                          std::string* warn, int req_width, int req_height,
                          const unsigned char* bytes, int size, void* user) {
  auto* guard = static_cast<LoadGuard*>(user);
  // The size comes from the header, before stb_image allocates the pixels.
  std::string refusal = PngChunkRefusal(bytes, static_cast<size_t>(size));
  if (refusal.empty()) {
    refusal = TextureRefusal(ReadImageHeader(bytes, static_cast<size_t>(size)),
                             &guard->texture_bytes_);
  }
  if (refusal.empty()) {
    return tinygltf::LoadImageData(image, index, err, warn, req_width, req_height, bytes,
                                   size, nullptr);
  }
  if (guard->refusal_.empty()) {
    guard->refused_field_ = "images[" + std::to_string(index) + "]";
    guard->refusal_ = refusal;
  }
  if (err) *err += refusal + "\n";
  return false;
}

}  // namespace ptisim::sim::gltf
