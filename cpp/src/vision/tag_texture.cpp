#include "myoctl/vision/tag_texture.h"

#include <cstdio>
#include <stdexcept>

#include "apriltag_handles.h"
#include "png_writer.h"
#include "myoctl/core/errors.h"

namespace myoctl::vision {

Image make_tag_image(const std::string& family, int id, int pixels) {
  const detail::UniqueFamily fam = detail::make_family(family);
  const int n_codes = static_cast<int>(fam->ncodes);
  if (id < 0 || id >= n_codes) {
    throw_argument_error("id", "must be in [0, " + std::to_string(n_codes - 1) + "] for " + family + ", got " +
                                   std::to_string(id));
  }
  const int cells = fam->total_width;
  if (pixels <= 0 || pixels % cells != 0) {
    throw_argument_error("pixels", "must be a positive multiple of " + std::to_string(cells) + " (the cells across a " +
                                       family + " tag), got " + std::to_string(pixels));
  }
  // apriltag_to_image: total_width × total_width, one byte per cell, row 0 at
  // the tag's top, white border included.
  const detail::UniqueImageU8 cell_image(apriltag_to_image(fam.get(), id));
  if (!cell_image || cell_image->width != cells || cell_image->height != cells) {
    throw std::runtime_error("make_tag_image: libapriltag returned no image for " + family + " id " + std::to_string(id));
  }
  const int scale = pixels / cells;
  Image image(pixels, pixels, 1);
  for (int r = 0; r < pixels; ++r) {
    const std::uint8_t* src = cell_image->buf + static_cast<std::ptrdiff_t>(r / scale) * cell_image->stride;
    std::uint8_t* dst = image.data.data() + static_cast<std::ptrdiff_t>(r) * pixels;
    for (int c = 0; c < pixels; ++c) dst[c] = src[c / scale];
  }
  return image;
}

void make_tag_texture(const std::string& family, int id, int pixels, const std::string& path) {
  if (path.size() < 5 || path.compare(path.size() - 4, 4, ".png") != 0) {
    throw_argument_error("path", "must end in .png, got '" + path + "'");
  }
  detail::write_png(make_tag_image(family, id, pixels), path);
}

std::string tag_texture_name(const std::string& family, int id) {
  char digits[16];
  std::snprintf(digits, sizeof(digits), "%05d", id);
  return family + "_" + digits + ".png";
}

}  // namespace myoctl::vision
