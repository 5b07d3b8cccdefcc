list(APPEND SEMREC_ENGINE_SOURCES
  camera/camera.cc
  camera/camera_model.cc
  camera/rigid3d.cc)
list(APPEND SEMREC_ENGINE_HEADERS
  camera/camera.h
  camera/camera_model.h
  camera/rigid3d.h
  camera/up_axis.h)
