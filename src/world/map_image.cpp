// The image half of a map_server map, read by the libraries Debian ships: netpbm for
// PGM/PPM/PAM and libpng for PNG. Each pixel becomes the mean of its colour channels and its alpha.
#include <png.h>

#include <csetjmp>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <string>

extern "C" {
#include <netpbm/pam.h>
}

#include "fleetform/world/occupancy_grid.hpp"

namespace fleetform::world {

namespace {

constexpr long long kMaxPixels = 1LL << 28;

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& message) {
  throw MapError(file.string() + ": " + message);
}

// netpbm reports errors through one global handler and a global jump buffer (or exits the
// process): both are set for the duration of one read, under this mutex.
std::mutex netpbm_mutex;
char netpbm_message[512];
void keep_netpbm_message(const char* message) {
  std::snprintf(netpbm_message, sizeof netpbm_message, "%s", message);
}

// Only trivially destructible locals live between setjmp and a possible longjmp out of netpbm.
bool read_netpbm(std::FILE* file, MapImage& out, std::string& error) {
  struct pam pam;
  tuple* volatile row = nullptr;
  jmp_buf jump;
  jmp_buf* saved = nullptr;
  pm_setjmpbufsave(&jump, &saved);
  if (setjmp(jump) != 0) {
    pm_setjmpbuf(saved);
    if (row != nullptr) pnm_freepamrow(row);
    error = netpbm_message;
    return false;
  }
  // PAM_STRUCT_SIZE(tuple_type), without the macro's member access through a null pointer
  // (undefined behaviour that UBSan reports).
  pnm_readpaminit(file, &pam, offsetof(struct pam, tuple_type) + sizeof(pam.tuple_type));
  if (static_cast<long long>(pam.width) * pam.height > kMaxPixels || pam.depth < 1 ||
      pam.depth > 4) {
    pm_setjmpbuf(saved);
    error = "unsupported image: " + std::to_string(pam.width) + " x " + std::to_string(pam.height) +
            " pixels, " + std::to_string(pam.depth) + " channels";
    return false;
  }
  out.width = pam.width;
  out.height = pam.height;
  const std::size_t n = static_cast<std::size_t>(pam.width) * static_cast<std::size_t>(pam.height);
  out.value.assign(n, 0);
  out.alpha.assign(n, 255);
  row = pnm_allocpamrow(&pam);
  // Gray and gray+alpha: one colour channel; RGB and RGBA: three.
  const unsigned colours = pam.depth >= 3 ? 3 : 1;
  const bool has_alpha = pam.depth == 2 || pam.depth == 4;
  const double to_8bit = 255.0 / static_cast<double>(pam.maxval);
  for (int r = 0; r < pam.height; ++r) {
    pnm_readpamrow(&pam, row);
    for (int c = 0; c < pam.width; ++c) {
      double sum = 0.0;
      for (unsigned k = 0; k < colours; ++k) sum += static_cast<double>(row[c][k]);
      const std::size_t i = static_cast<std::size_t>(r) * pam.width + c;
      out.value[i] = static_cast<std::uint8_t>(std::lround(sum / colours * to_8bit));
      if (has_alpha) {
        out.alpha[i] = static_cast<std::uint8_t>(std::lround(row[c][pam.depth - 1] * to_8bit));
      }
    }
  }
  pnm_freepamrow(row);
  pm_setjmpbuf(saved);
  return true;
}

MapImage read_pnm(const std::filesystem::path& path) {
  const std::lock_guard<std::mutex> lock(netpbm_mutex);
  static std::once_flag init;
  std::call_once(init, [] { pm_init("fleetform", 0); });
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr)
    fail(path, "cannot open the map image: " + std::string(std::strerror(errno)));
  pm_setusererrormsgfn(keep_netpbm_message);
  MapImage image;
  std::string error;
  const bool ok = read_netpbm(file, image, error);
  pm_setusererrormsgfn(nullptr);
  std::fclose(file);
  if (!ok) fail(path, "not a valid PGM/PPM/PAM image: " + error);
  return image;
}

MapImage read_png(const std::filesystem::path& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    fail(path, "not a valid PNG image: " + std::string(png.message));
  }
  if (static_cast<long long>(png.width) * png.height > kMaxPixels) {
    png_image_free(&png);
    fail(path, "unsupported image: more than 2^28 pixels");
  }
  png.format = PNG_FORMAT_RGBA;  // gray is replicated to r = g = b; no alpha reads as 255
  std::vector<std::uint8_t> rgba(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, rgba.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    fail(path, "not a valid PNG image: " + message);
  }
  MapImage image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  const std::size_t n = static_cast<std::size_t>(png.width) * png.height;
  image.value.resize(n);
  image.alpha.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int sum = rgba[4 * i] + rgba[4 * i + 1] + rgba[4 * i + 2];
    image.value[i] = static_cast<std::uint8_t>((sum + 1) / 3);  // round(sum / 3)
    image.alpha[i] = rgba[4 * i + 3];
  }
  return image;
}

}  // namespace

MapImage read_map_image(const std::filesystem::path& image_path) {
  std::ifstream in(image_path, std::ios::binary);
  if (!in) fail(image_path, "cannot open the map image");
  char magic[8] = {};
  in.read(magic, sizeof magic);
  const std::streamsize got = in.gcount();
  if (got >= 8 && std::memcmp(magic, "\x89PNG\r\n\x1a\n", 8) == 0) return read_png(image_path);
  if (got >= 2 && magic[0] == 'P' && magic[1] >= '1' && magic[1] <= '7')
    return read_pnm(image_path);
  fail(image_path, "the map image is neither PGM/PPM/PAM (netpbm) nor PNG");
}

}  // namespace fleetform::world
