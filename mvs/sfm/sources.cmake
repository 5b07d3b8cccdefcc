# mvs/sfm: camera poses for a folder of photos, by driving the COLMAP binary
# or from given calibrations; up direction and region of interest.
list(APPEND SEMREC_MVS_SOURCES
  sfm/colmap_database.cc
  sfm/colmap_runner.cc
  sfm/exact_matcher.cc
  sfm/depth_roi.cc
  sfm/image_folder.cc
  sfm/match_list.cc
  sfm/matcher_choice.cc
  sfm/posed_dataset.cc
  sfm/scene_frame.cc
  sfm/subprocess.cc)
list(APPEND SEMREC_MVS_HEADERS
  sfm/colmap_database.h
  sfm/colmap_runner.h
  sfm/exact_matcher.h
  sfm/depth_roi.h
  sfm/image_folder.h
  sfm/match_list.h
  sfm/matcher_choice.h
  sfm/posed_dataset.h
  sfm/scene_frame.h
  sfm/subprocess.h)
