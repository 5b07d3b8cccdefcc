# mvs/sfm: camera poses for a folder of photos, by driving the COLMAP binary
# or from given calibrations.
list(APPEND SEMREC_MVS_SOURCES
  sfm/image_folder.cc)
list(APPEND SEMREC_MVS_HEADERS
  sfm/image_folder.h)
