#include "png_image.hpp"

#include <cairo.h>
#include <cstring>
#include <memory>
#include <string>

#include "hymesh/error.hpp"

namespace hymesh {

namespace {
struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
}  // namespace

RgbImage read_png(const std::filesystem::path& path) {
  Surface s(cairo_image_surface_create_from_png(path.c_str()));
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    throw InputError(path.string(), std::string("cannot read the PNG: ") +
                                        cairo_status_to_string(cairo_surface_status(s.get())));
  cairo_surface_flush(s.get());
  RgbImage img;
  img.width = cairo_image_surface_get_width(s.get());
  img.height = cairo_image_surface_get_height(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  const cairo_format_t format = cairo_image_surface_get_format(s.get());
  const unsigned char* data = cairo_image_surface_get_data(s.get());
  img.rgb.resize(3 * static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                           static_cast<std::size_t>(x));
      if (format == CAIRO_FORMAT_ARGB32 || format == CAIRO_FORMAT_RGB24) {
        std::uint32_t p;
        std::memcpy(&p, data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
        img.rgb[i] = static_cast<std::uint8_t>((p >> 16) & 0xffu);
        img.rgb[i + 1] = static_cast<std::uint8_t>((p >> 8) & 0xffu);
        img.rgb[i + 2] = static_cast<std::uint8_t>(p & 0xffu);
      } else {
        const unsigned char g = format == CAIRO_FORMAT_A8 ? data[y * stride + x] : 0;
        img.rgb[i] = img.rgb[i + 1] = img.rgb[i + 2] = g;
      }
    }
  return img;
}

}  // namespace hymesh
