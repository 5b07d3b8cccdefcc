#include "mvs/sfm/image_folder.h"

#include <algorithm>
#include <cctype>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/core/errors.h"

namespace semrec {

bool IsImageFileName(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".tif" ||
         ext == ".tiff" || ext == ".bmp";
}

std::vector<std::filesystem::path> ListImages(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw IoError(dir, "image folder does not exist");
  if (!fs::is_directory(dir, ec)) throw IoError(dir, "is not a directory (expected a folder of photos)");
  std::vector<fs::path> images;
  fs::directory_iterator it(dir, ec);
  if (ec) throw IoError(dir, "cannot list the image folder: " + ec.message());
  for (const fs::directory_entry& entry : it) {
    if (entry.is_regular_file(ec) && IsImageFileName(entry.path())) images.push_back(entry.path());
  }
  if (images.empty()) {
    throw IoError(dir, "holds no image file (.jpg .jpeg .png .tif .tiff .bmp)");
  }
  std::sort(images.begin(), images.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  return images;
}

void CheckImagesReadable(const std::vector<std::filesystem::path>& images) {
  std::vector<std::filesystem::path> bad;
  for (const std::filesystem::path& image : images) {
    // Reduced greyscale decoding reads a JPEG at 1/8 of its size: the whole
    // stream is still parsed, at a fraction of the cost.
    const cv::Mat m = cv::imread(image.string(), cv::IMREAD_REDUCED_GRAYSCALE_8);
    if (m.empty()) bad.push_back(image);
  }
  if (bad.empty()) return;
  throw IoError(bad.front(), bad.size() == 1
                                 ? std::string("cannot be decoded as an image")
                                 : fmt::format("cannot be decoded as an image ({} more of the {} images cannot either)",
                                               bad.size() - 1, images.size()));
}

}  // namespace semrec
