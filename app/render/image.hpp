#pragma once
// An RGBA8 image in memory (top row first), PNG files, and the comparison the golden tests use.
#include <cstdint>
#include <string>
#include <vector>

namespace merge::render {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  bool operator==(const Rgba&) const = default;
};

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width*height*4 bytes, top row first

  bool empty() const { return width <= 0 || height <= 0; }
  Rgba at(int x, int y) const;  // (0,0) is the top-left pixel; x, y must be inside
};

/// Writes `image` as PNG. Returns false (and sets *error) on failure.
bool write_png(const Image& image, const std::string& path, std::string* error);
/// Reads a PNG into RGBA8. Returns false (and sets *error) on failure.
bool read_png(const std::string& path, Image* image, std::string* error);

struct ImageDiff {
  bool same_size = false;
  std::int64_t pixels = 0;            // pixels compared
  std::int64_t differing_pixels = 0;  // pixels whose any channel differs by more than `tolerance`
  int max_channel_delta = 0;          // largest |difference| of one channel
  double fraction() const;            // differing_pixels / all pixels
};
/// Per-pixel comparison; a channel differing by at most `tolerance` counts as equal.
ImageDiff compare_images(const Image& a, const Image& b, int tolerance);

/// Colour distance used by pixel checks: max over r, g, b of |a - b|.
int colour_distance(Rgba a, Rgba b);

}  // namespace merge::render
