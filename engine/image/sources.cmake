# engine/image: per-view 2D maps (depth, confidence, normals, class scores,
# labels) and their file formats (docs/formats.md, "Per-view maps").
list(APPEND SEMREC_ENGINE_SOURCES
  image/colmap_map_io.cc
  image/exr_header_check.cc
  image/exr_io.cc
  image/image_checks.cc
  image/image_size.cc
  image/label_png_io.cc
  image/map_io.cc
  image/pfm_io.cc
  image/preview.cc)
list(APPEND SEMREC_ENGINE_HEADERS
  image/byte_io.h
  image/colmap_map_io.h
  image/exr_io.h
  image/image.h
  image/image_checks.h
  image/image_size.h
  image/label_png_io.h
  image/map_io.h
  image/pfm_io.h
  image/preview.h)
