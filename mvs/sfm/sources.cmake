# mvs/sfm: camera poses for a folder of photos, by driving the COLMAP binary
# or from given calibrations; up direction and region of interest.
list(APPEND SEMREC_MVS_SOURCES
  sfm/colmap_runner.cc
  sfm/depth_roi.cc
  sfm/image_folder.cc
  sfm/matcher_choice.cc
  sfm/posed_dataset.cc
  sfm/scene_frame.cc
  sfm/subprocess.cc)
list(APPEND SEMREC_MVS_HEADERS
  sfm/colmap_runner.h
  sfm/depth_roi.h
  sfm/image_folder.h
  sfm/matcher_choice.h
  sfm/posed_dataset.h
  sfm/scene_frame.h
  sfm/subprocess.h)
