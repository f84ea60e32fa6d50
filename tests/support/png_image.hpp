#pragma once
// PNG files read back for the picture tests: 8-bit RGB, row-major from the top-left.
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace hymesh {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes per pixel
  std::array<std::uint8_t, 3> pixel(int x, int y) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                               static_cast<std::size_t>(x));
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};
// Throws InputError when the file is missing or not a PNG.
RgbImage read_png(const std::filesystem::path& path);

}  // namespace hymesh
