// An 8-bit gray image written as a PNG, with zlib (already the
// archives' checksum) instead of OpenCV's imgcodecs: on Debian that module
// links GDAL and about a hundred libraries more, and loading them cost every
// process that loads myoctl about 0.1 s (each GoogleTest case, each
// `import myoctl`), for the one PNG writer the tag textures need.
#pragma once

#include <string>

#include "myoctl/vision/image.h"

namespace myoctl::vision::detail {

// Writes the gray `image` (channels 1) to `path`, replacing it; unfiltered
// rows, zlib's default compression. std::runtime_error naming the path when the
// file cannot be written.
void write_png(const Image& image, const std::string& path);

}  // namespace myoctl::vision::detail
