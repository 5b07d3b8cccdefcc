list(APPEND SEMREC_ENGINE_SOURCES
  core/atomic_file.cc
  core/errors.cc
  core/json_depth.cc
  core/label_set.cc
  core/log.cc
  core/memory.cc)
list(APPEND SEMREC_ENGINE_HEADERS
  core/atomic_file.h
  core/errors.h
  core/json_depth.h
  core/label_set.h
  core/log.h
  core/memory.h
  core/parallel.h)
