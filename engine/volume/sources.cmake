list(APPEND SEMREC_ENGINE_SOURCES
  volume/grid_spec.cc
  volume/labeled_volume.cc
  volume/vdb_byte_reader.cc
  volume/vdb_file_check.cc
  volume/vdb_meta_check.cc
  volume/vdb_tree_check.cc
  volume/volume_io.cc)
list(APPEND SEMREC_ENGINE_HEADERS
  volume/grid_spec.h
  volume/labeled_volume.h
  volume/labeled_volume_vdb.h
  volume/vdb_file_check.h
  volume/volume_io.h)
