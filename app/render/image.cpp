#include "render/image.hpp"

#include <algorithm>
#include <cstdlib>

#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb_image.h>
#include <stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace merge::render {

Rgba Image::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) * 4;
  return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

bool write_png(const Image& image, const std::string& path, std::string* error) {
  if (image.empty() || image.rgba.size() != static_cast<std::size_t>(image.width) *
                                                static_cast<std::size_t>(image.height) * 4) {
    if (error != nullptr) *error = "write_png: empty or malformed image for " + path;
    return false;
  }
  // Opaque RGB and one fixed row filter ("up", good on flat plot areas): stb would otherwise
  // try all five filters on every row, which costs more than the rendering.
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(image.width) *
                                static_cast<std::size_t>(image.height) * 3);
  for (std::size_t i = 0, j = 0; i < image.rgba.size(); i += 4, j += 3) {
    rgb[j] = image.rgba[i];
    rgb[j + 1] = image.rgba[i + 1];
    rgb[j + 2] = image.rgba[i + 2];
  }
  stbi_write_force_png_filter = 2;
  stbi_write_png_compression_level = 2;
  if (stbi_write_png(path.c_str(), image.width, image.height, 3, rgb.data(), image.width * 3) ==
      0) {
    if (error != nullptr) *error = "cannot write PNG file " + path;
    return false;
  }
  return true;
}

bool read_png(const std::string& path, Image* image, std::string* error) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 4);
  if (data == nullptr) {
    if (error != nullptr) *error = "cannot read PNG file " + path + ": " + stbi_failure_reason();
    return false;
  }
  image->width = w;
  image->height = h;
  image->rgba.assign(data, data + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  stbi_image_free(data);
  return true;
}

double ImageDiff::fraction() const {
  return pixels == 0 ? 0.0 : static_cast<double>(differing_pixels) / static_cast<double>(pixels);
}

ImageDiff compare_images(const Image& a, const Image& b, int tolerance) {
  ImageDiff d;
  d.same_size = a.width == b.width && a.height == b.height && a.rgba.size() == b.rgba.size();
  if (!d.same_size) return d;
  d.pixels = static_cast<std::int64_t>(a.rgba.size() / 4);
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
    int worst = 0;
    for (std::size_t c = 0; c < 4; ++c)
      worst = std::max(worst, std::abs(int{a.rgba[i + c]} - int{b.rgba[i + c]}));
    d.max_channel_delta = std::max(d.max_channel_delta, worst);
    if (worst > tolerance) ++d.differing_pixels;
  }
  return d;
}

int colour_distance(Rgba a, Rgba b) {
  return std::max({std::abs(int{a.r} - int{b.r}), std::abs(int{a.g} - int{b.g}),
                   std::abs(int{a.b} - int{b.b})});
}

}  // namespace merge::render
