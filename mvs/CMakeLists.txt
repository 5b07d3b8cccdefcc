# mvs: from photos to the inputs of the data terms. Poses through the COLMAP
# binary (mvs/sfm), plane-sweep depth maps (mvs/stereo), class scores from ONNX
# networks through OpenCV DNN (mvs/scores). One library target; each area lists
# its files in its own sources.cmake, like the engine.
set(SEMREC_MVS_SOURCES)
set(SEMREC_MVS_HEADERS)
file(GLOB _mvs_areas LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*/sources.cmake")
list(SORT _mvs_areas)
foreach(area_file ${_mvs_areas})
  include(${area_file})
endforeach()

semrec_add_library(mvs
  SOURCES ${SEMREC_MVS_SOURCES}
  HEADERS ${SEMREC_MVS_HEADERS}
  PUBLIC_DEPS semrec::engine
  PRIVATE_DEPS semrec::dataterms semrec_opencv_dnn semrec_opencv_calib3d SQLite::SQLite3 TBB::tbb)
