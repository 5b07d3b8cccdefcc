# dataterms: per-voxel evidence from depth maps and class scores (TV-Flux,
# semantic unary with sky, TSDF). Depends on the engine only.
semrec_add_library(dataterms
  SOURCES block_volume.cc dataterm_options.cc tsdf.cc unary_volume.cc view_evidence.cc
  HEADERS block_volume.h dataterm_options.h tsdf.h unary_volume.h view_evidence.h
          view_batches.h voxel_projection.h
  PUBLIC_DEPS semrec::engine
  PRIVATE_DEPS TBB::tbb)
# The class-cost passes of view_evidence.cc are written branch-free for the
# vectoriser; with trapping math GCC may not if-convert a comparison (it could
# raise a flag) and leaves them scalar. Results do not change (element-wise
# IEEE operations either way), as for mvs/stereo/plane_sweep.cc.
set_source_files_properties(view_evidence.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
