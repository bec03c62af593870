#pragma once
// Internal to sim_scene: checks gltf_import.cc makes on a glTF file's input
// where tinygltf 2.7 has none. Its JSON reader recurses once per nesting
// level (30,000 levels overflow the stack), it follows buffer and image URIs
// anywhere on disk (and then into the working folder), opens FIFOs, and
// decodes every image in full before the importer sees its size. tinygltf
// itself stays in the .cc files.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tinygltf {
class TinyGLTF;
struct Image;
}  // namespace tinygltf

namespace ptisim::sim::gltf {

// Deepest nesting of JSON arrays and objects a glTF file may have (the root
// object is level 1; glTF's own structure needs about 6).
inline constexpr int kMaxJsonDepth = 256;
// Largest texture width or height, pixels.
inline constexpr int kMaxTextureSidePx = 8192;
// Largest estimated memory of all the scene's textures, bytes.
inline constexpr uint64_t kMaxTextureBytes = uint64_t{2} << 30;

// Throws InputError for file `path` when arrays and objects in the JSON text
// nest deeper than kMaxJsonDepth. One pass; brackets inside strings (with
// their escapes) do not count.
void CheckJsonDepth(const char* json, size_t size, const std::string& path);

// Throws InputError for file `path` unless every buffer and image URI in the
// glTF JSON text is a data: URI or a relative path that stays inside
// `folder` once percent-decoded (as tinygltf decodes it), normalised and
// resolved through symlinks, and names a regular file if it exists.
void CheckUris(const char* json, size_t size, const std::string& folder,
               const std::string& path);

// True when `file` lies inside `folder` after normalisation and symlinks.
bool InsideFolder(const std::string& file, const std::string& folder);

// Pixel size and sample size of an image, from its header.
struct ImageHeader {
  uint32_t width = 0;        // pixels
  uint32_t height = 0;       // pixels
  int bytes_per_sample = 1;  // 1, or 2 for 16-bit PNG and 12-bit JPEG
};
// The header of a PNG or JPEG file in memory; nullopt for anything else
// (glTF 2.0 images are PNG or JPEG) or a header cut short.
std::optional<ImageHeader> ReadImageHeader(const unsigned char* bytes, size_t size);
// Why a PNG's chunks do not fit its bytes ("" when they do, and for anything
// not PNG): every chunk's length must lie within the file, up to an IEND.
// stb_image (tinygltf's decoder) reserves an IDAT chunk's stated length
// before reading it, so a 4 KB file claiming a 1.8 GB chunk would take that.
std::string PngChunkRefusal(const unsigned char* bytes, size_t size);
// Memory a texture of that header takes once imported, bytes: tinygltf's
// RGBA copy plus the scene's sRGB texture and its mip chain.
uint64_t TextureBytes(const ImageHeader& header);

// Why an image with `header` (nullopt: not PNG or JPEG) cannot be a texture
// of the scene whose textures take `*texture_bytes` so far, "" when it can;
// adds its TextureBytes when it passes the size check.
std::string TextureRefusal(const std::optional<ImageHeader>& header,
                           uint64_t* texture_bytes);

// Keeps one tinygltf load within bounds while it lives: the loader opens
// only regular files inside `folder` (it would also try the working folder),
// and decodes an image only when its header shows at most kMaxTextureSidePx
// a side and the scene's textures stay within kMaxTextureBytes, starting
// from `texture_bytes` already in the scene.
class LoadGuard {
 public:
  LoadGuard(tinygltf::TinyGLTF* loader, const std::string& folder,
            uint64_t texture_bytes);
  LoadGuard(const LoadGuard&) = delete;
  LoadGuard& operator=(const LoadGuard&) = delete;

  // Why an image was refused, "" when none was; and its field ("images[2]").
  const std::string& refusal() const { return refusal_; }
  const std::string& refused_field() const { return refused_field_; }

 private:
  static bool FileExists(const std::string& file, void* guard);
  static bool ReadWholeFile(std::vector<unsigned char>* out, std::string* err,
                            const std::string& file, void* guard);
  static bool LoadImage(tinygltf::Image* image, int index, std::string* err,
                        std::string* warn, int req_width, int req_height,
                        const unsigned char* bytes, int size, void* guard);

  std::string folder_;
  uint64_t texture_bytes_;
  std::string refusal_;
  std::string refused_field_;
};

}  // namespace ptisim::sim::gltf
