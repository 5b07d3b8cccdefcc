// The photos a user points semrec at: the image files of one folder, in a
// fixed (sorted) order so that every later stage numbers views the same way.
//
//   std::vector<std::filesystem::path> photos = ListImages("photos/");
//   // photos/0001.jpg, photos/0002.jpg, ... (throws IoError when empty)
//   CheckImagesReadable(photos);   // IoError naming the files OpenCV cannot decode
#pragma once

#include <filesystem>
#include <vector>

namespace semrec {

// True for the extensions COLMAP and OpenCV both read (case-insensitive):
// .jpg .jpeg .png .tif .tiff .bmp.
bool IsImageFileName(const std::filesystem::path& path);

// The image files directly inside `dir` (not recursive), sorted by file name.
// Throws IoError naming `dir` when it does not exist, is not a directory,
// cannot be listed, or holds no image file.
std::vector<std::filesystem::path> ListImages(const std::filesystem::path& dir);

// Decodes every image (at reduced size where the codec allows) and throws
// IoError naming the first unreadable file and how many others are unreadable,
// so that a broken photo fails before minutes of SfM rather than inside it.
void CheckImagesReadable(const std::vector<std::filesystem::path>& images);

}  // namespace semrec
