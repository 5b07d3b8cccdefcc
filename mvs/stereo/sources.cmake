# mvs/stereo: multi-view plane-sweep stereo (docs/stereo.md): neighbour views,
# depth ranges, ZNCC costs, the sweep, filters, the per-dataset driver and the
# depth fill inside class segments.
list(APPEND SEMREC_MVS_SOURCES
  stereo/depth_accuracy.cc
  stereo/depth_fill.cc
  stereo/depth_filters.cc
  stereo/depth_maps.cc
  stereo/homography_warp.cc
  stereo/homography_warp.h  # internal: includes OpenCV, not installed
  stereo/plane_sweep.cc
  stereo/plane_sweep_options.cc
  stereo/stereo_io.cc
  stereo/view_selection.cc
  stereo/zncc.cc
  stereo/zncc_cv.h)  # internal: includes OpenCV, not installed
list(APPEND SEMREC_MVS_HEADERS
  stereo/depth_accuracy.h
  stereo/depth_fill.h
  stereo/depth_filters.h
  stereo/depth_maps.h
  stereo/plane_sweep.h
  stereo/plane_sweep_options.h
  stereo/stereo_io.h
  stereo/view_selection.h
  stereo/zncc.h)
# The sweep's per-pixel cost loop is written branch-free for the vectoriser;
# without these GCC keeps a branch around sqrt (errno) and leaves it scalar.
# Results do not change (element-wise IEEE operations either way).
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/plane_sweep.cc
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
# The warp's AVX2 and scalar paths must round alike; no fused multiply-adds
# even where the build targets a CPU that has them (-march=native).
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/homography_warp.cc
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
