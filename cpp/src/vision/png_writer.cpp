#include "png_writer.h"

#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace myoctl::vision::detail {

namespace {

void put_be32(std::vector<unsigned char>& out, std::uint32_t v) {
  out.push_back(static_cast<unsigned char>(v >> 24));
  out.push_back(static_cast<unsigned char>(v >> 16));
  out.push_back(static_cast<unsigned char>(v >> 8));
  out.push_back(static_cast<unsigned char>(v));
}

// A chunk: length, type, data, CRC-32 of type and data (PNG spec, section 5.3).
void put_chunk(std::vector<unsigned char>& out, const char type[4], const std::vector<unsigned char>& data) {
  put_be32(out, static_cast<std::uint32_t>(data.size()));
  const std::size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32_z(0L, out.data() + type_at, out.size() - type_at);
  put_be32(out, static_cast<std::uint32_t>(crc));
}

}  // namespace

void write_png(const Image& image, const std::string& path) {
  if (image.channels != 1) {
    throw std::invalid_argument("image: channels must be 1 (gray), got " + std::to_string(image.channels));
  }
  if (image.width <= 0 || image.height <= 0 ||
      image.data.size() != static_cast<std::size_t>(image.row_stride()) * static_cast<std::size_t>(image.height)) {
    throw std::invalid_argument("image: size does not match its width, height and channels");
  }
  // Each row is preceded by its filter type, 0 (none).
  const std::size_t row = static_cast<std::size_t>(image.row_stride());
  std::vector<unsigned char> raw;
  raw.reserve((row + 1) * static_cast<std::size_t>(image.height));
  for (int r = 0; r < image.height; ++r) {
    raw.push_back(0);
    const auto* src = image.data.data() + row * static_cast<std::size_t>(r);
    raw.insert(raw.end(), src, src + row);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<unsigned char> packed(packed_size);
  if (compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()), Z_DEFAULT_COMPRESSION) != Z_OK) {
    throw std::runtime_error("write_png: zlib could not compress the image for '" + path + "'");
  }
  packed.resize(packed_size);

  std::vector<unsigned char> header;
  put_be32(header, static_cast<std::uint32_t>(image.width));
  put_be32(header, static_cast<std::uint32_t>(image.height));
  // Bit depth 8, colour type 0 (gray), deflate, filter method 0, no interlace.
  header.insert(header.end(), {8, 0, 0, 0, 0});

  std::vector<unsigned char> file = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  put_chunk(file, "IHDR", header);
  put_chunk(file, "IDAT", packed);
  put_chunk(file, "IEND", {});

  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) throw std::runtime_error("write_png: cannot write '" + path + "'");
  if (std::fwrite(file.data(), 1, file.size(), f.get()) != file.size() || std::fflush(f.get()) != 0) {
    throw std::runtime_error("write_png: cannot write '" + path + "' (disk full?)");
  }
}

}  // namespace myoctl::vision::detail
