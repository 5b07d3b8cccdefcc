# dataterms: per-voxel evidence from depth maps and class scores (TV-Flux,
# semantic unary with sky, TSDF). Depends on the engine only.
semrec_add_library(dataterms
  SOURCES block_volume.cc dataterm_options.cc tsdf.cc unary_volume.cc view_evidence.cc
  HEADERS block_volume.h dataterm_options.h tsdf.h unary_volume.h view_evidence.h
          view_batches.h voxel_projection.h
  PUBLIC_DEPS semrec::engine
  PRIVATE_DEPS TBB::tbb)
