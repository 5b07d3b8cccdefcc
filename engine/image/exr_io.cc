#include "engine/image/exr_io.h"

#include <cmath>
#include <cstdint>
#include <exception>
#include <fstream>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringVectorAttribute.h>
#include <fmt/format.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/image/exr_header_check.h"
#include "engine/image/image_checks.h"

namespace fs = std::filesystem;

namespace semrec {
namespace {

constexpr const char* kChannelOrderAttribute = "semrec_channels";
constexpr float kHalfMax = 65504.0f;

Imf::Compression ToImf(ExrCompression c) {
  switch (c) {
    case ExrCompression::kNone: return Imf::NO_COMPRESSION;
    case ExrCompression::kRle: return Imf::RLE_COMPRESSION;
    case ExrCompression::kZips: return Imf::ZIPS_COMPRESSION;
    case ExrCompression::kZip: return Imf::ZIP_COMPRESSION;
    case ExrCompression::kPiz: return Imf::PIZ_COMPRESSION;
  }
  throw ValueError(fmt::format("unknown ExrCompression {}", static_cast<int>(c)));
}

// The channel order to present: semrec's own when the attribute names exactly
// the stored channels, else the file's order (sorted by name).
std::vector<std::string> ChannelOrder(const Imf::Header& header,
                                      const std::vector<std::string>& file_order) {
  const auto* attr = header.findTypedAttribute<Imf::StringVectorAttribute>(kChannelOrderAttribute);
  if (attr == nullptr) return file_order;
  const std::vector<std::string>& order = attr->value();
  const std::set<std::string> listed(order.begin(), order.end());
  const std::set<std::string> stored(file_order.begin(), file_order.end());
  if (listed.size() != order.size() || listed != stored) return file_order;
  return order;
}

// OpenEXR sizes its line-offset and tile tables from the header while opening
// a file, before semrec can look at the data window. OpenEXR 3.1 survives the
// damaged headers tried (a 2^28-line window fails at the offset table's first
// short read), but with a limit set its own header check refuses them before
// it allocates anything, with a message that names the size. The limits are
// the side limit every image reader applies (image_checks.h) and
// 4096 px a tile side (tiles are 32-256 px in practice; a 2^20 px tile
// buffer would be the same trap).
void LimitOpenExrSizes() {
  static std::once_flag once;
  std::call_once(once, [] {
    constexpr int kSide = static_cast<int>(image_detail::kMaxSidePx);
    constexpr int kTileSide = 4096;
    Imf::Header::setMaxImageSize(kSide, kSide);
    Imf::Header::setMaxTileSize(kTileSide, kTileSide);
  });
}

FloatImage ReadExrUnchecked(const fs::path& path) {
  LimitOpenExrSizes();
  CheckExrHeaders(path);
  Imf::InputFile file(path.c_str());
  const Imf::Header& header = file.header();
  const Imath::Box2i dw = header.dataWindow();
  const std::int64_t width = std::int64_t{dw.max.x} - dw.min.x + 1;
  const std::int64_t height = std::int64_t{dw.max.y} - dw.min.y + 1;

  std::vector<std::string> file_order;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
      throw FormatError(path,
                        fmt::format("channel '{}' is subsampled ({}x{}); only full-"
                                    "resolution channels are supported",
                                    it.name(), it.channel().xSampling, it.channel().ySampling));
    file_order.emplace_back(it.name());
  }
  if (width <= 0 || height <= 0) throw FormatError(path, "data window is empty");
  image_detail::CheckHeaderSize(path, static_cast<std::uint64_t>(width),
                                static_cast<std::uint64_t>(height), file_order.size());
  if (!file.isComplete()) throw FormatError(path, "file is truncated (pixels missing)");

  FloatImage image(static_cast<int>(width), static_cast<int>(height),
                   ChannelOrder(header, file_order));
  const size_t x_stride = sizeof(float) * static_cast<size_t>(image.channels());
  const size_t y_stride = x_stride * static_cast<size_t>(width);
  Imf::FrameBuffer frame_buffer;
  for (int c = 0; c < image.channels(); ++c) {
    frame_buffer.insert(
        image.channel_names[c],
        Imf::Slice::Make(Imf::FLOAT, &image.data[static_cast<size_t>(c)], dw, x_stride, y_stride));
  }
  file.setFrameBuffer(frame_buffer);
  file.readPixels(dw.min.y, dw.max.y);
  return image;
}

}  // namespace

bool ExrOptions::Check(std::string* why) const {
  std::string message;
  if (pixel_type != ExrPixelType::kFloat && pixel_type != ExrPixelType::kHalf) {
    message = fmt::format("pixel_type = {}: must be kFloat or kHalf", static_cast<int>(pixel_type));
  } else if (static_cast<int>(compression) < static_cast<int>(ExrCompression::kNone) ||
             static_cast<int>(compression) > static_cast<int>(ExrCompression::kPiz)) {
    message = fmt::format("compression = {}: must be kNone, kRle, kZips, kZip or kPiz",
                          static_cast<int>(compression));
  }
  if (message.empty()) return true;
  if (why != nullptr) *why = message;
  return false;
}

FloatImage ReadExr(const fs::path& path) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) {
      if (!fs::exists(path)) throw IoError(path, "file does not exist");
      throw IoError(path, "cannot open for reading");
    }
  }
  try {
    return ReadExrUnchecked(path);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    // OpenEXR reports bad magic, bad headers and short reads alike.
    throw FormatError(path, fmt::format("not a readable OpenEXR file: {}", e.what()));
  }
}

void WriteExr(const fs::path& path, const FloatImage& image, const ExrOptions& options) {
  image_detail::CheckWritableImage(path, image);
  std::string why;
  if (!options.Check(&why)) throw ValueError(fmt::format("{}: ExrOptions {}", path.string(), why));
  const bool half = options.pixel_type == ExrPixelType::kHalf;
  if (half) {
    for (size_t i = 0; i < image.data.size(); ++i) {
      const float v = image.data[i];
      if (std::isfinite(v) && std::fabs(v) > kHalfMax) {
        const size_t pixel = i / static_cast<size_t>(image.channels());
        throw ValueError(fmt::format(
            "{}: channel '{}' at pixel ({}, {}) is {}, beyond the half range +-{}; "
            "write it as float",
            path.string(), image.channel_names[i % static_cast<size_t>(image.channels())],
            pixel % static_cast<size_t>(image.width), pixel / static_cast<size_t>(image.width), v,
            kHalfMax));
      }
    }
  }

  Imf::Header header(image.width, image.height);
  header.compression() = ToImf(options.compression);
  for (const std::string& name : image.channel_names)
    header.channels().insert(name, Imf::Channel(half ? Imf::HALF : Imf::FLOAT));
  header.insert(kChannelOrderAttribute, Imf::StringVectorAttribute(image.channel_names));

  // OutputFile does not convert between pixel types: halves are converted
  // here (round to nearest) and written from their own buffer.
  std::vector<Imath::half> halves;
  if (half) halves.assign(image.data.begin(), image.data.end());
  const size_t value_size = half ? sizeof(Imath::half) : sizeof(float);
  const char* base = half ? reinterpret_cast<const char*>(halves.data())
                          : reinterpret_cast<const char*>(image.data.data());
  const size_t x_stride = value_size * static_cast<size_t>(image.channels());
  const size_t y_stride = x_stride * static_cast<size_t>(image.width);
  Imf::FrameBuffer frame_buffer;
  for (int c = 0; c < image.channels(); ++c) {
    frame_buffer.insert(image.channel_names[c],
                        Imf::Slice(half ? Imf::HALF : Imf::FLOAT,
                                   const_cast<char*>(base + value_size * static_cast<size_t>(c)),
                                   x_stride, y_stride));
  }

  WriteFileAtomically(path, [&](const fs::path& tmp) {
    try {
      // The file is complete only once OutputFile's destructor has written
      // the offset table: keep it inside this scope.
      Imf::OutputFile out(tmp.c_str(), header);
      out.setFrameBuffer(frame_buffer);
      out.writePixels(image.height);
    } catch (const std::exception& e) {
      throw IoError(path, fmt::format("cannot write OpenEXR file: {}", e.what()));
    }
  });
}

}  // namespace semrec
