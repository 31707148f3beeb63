#pragma once
// Decodes a PNG with cairo, loaded at run time (dlopen) so the test needs no extra link flags.
// cairo is there whenever PLplot's cairo driver is.
#include <dlfcn.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace fleetform::plot::test {

struct Image {
  bool ok = false;
  int width = 0, height = 0;
  std::vector<std::uint32_t> argb;  // 0xAARRGGBB

  /// Pixels within +-tol of (r, g, b) in every channel.
  long count(int r, int g, int b, int tol) const {
    long n = 0;
    for (std::uint32_t p : argb) {
      const int pr = (p >> 16) & 255, pg = (p >> 8) & 255, pb = p & 255;
      n += std::abs(pr - r) <= tol && std::abs(pg - g) <= tol && std::abs(pb - b) <= tol;
    }
    return n;
  }
};

inline Image decode_png(const std::filesystem::path& file, std::string& why) {
  Image img;
  void* lib = dlopen("libcairo.so.2", RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    why = std::string("cannot load libcairo.so.2 to decode PNGs: ") + dlerror();
    return img;
  }
  using Create = void* (*)(const char*);
  using IntOf = int (*)(void*);
  using DataOf = unsigned char* (*)(void*);
  using Destroy = void (*)(void*);
  auto create = reinterpret_cast<Create>(dlsym(lib, "cairo_image_surface_create_from_png"));
  auto status = reinterpret_cast<IntOf>(dlsym(lib, "cairo_surface_status"));
  auto width = reinterpret_cast<IntOf>(dlsym(lib, "cairo_image_surface_get_width"));
  auto height = reinterpret_cast<IntOf>(dlsym(lib, "cairo_image_surface_get_height"));
  auto stride = reinterpret_cast<IntOf>(dlsym(lib, "cairo_image_surface_get_stride"));
  auto data = reinterpret_cast<DataOf>(dlsym(lib, "cairo_image_surface_get_data"));
  auto destroy = reinterpret_cast<Destroy>(dlsym(lib, "cairo_surface_destroy"));
  if (!create || !status || !width || !height || !stride || !data || !destroy) {
    why = "libcairo.so.2 lacks the image-surface functions";
    return img;
  }
  void* s = create(file.c_str());
  if (status(s) != 0) {
    why = "cairo could not read " + file.string() + " (status " + std::to_string(status(s)) + ")";
    destroy(s);
    return img;
  }
  img.width = width(s);
  img.height = height(s);
  const int st = stride(s);
  const unsigned char* d = data(s);
  img.argb.resize(static_cast<std::size_t>(img.width) * img.height);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      img.argb[static_cast<std::size_t>(y) * img.width + x] =
          *reinterpret_cast<const std::uint32_t*>(d + static_cast<std::size_t>(y) * st + 4 * x);
  destroy(s);
  img.ok = true;
  return img;
}

}  // namespace fleetform::plot::test
