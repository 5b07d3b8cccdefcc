# mvs/scores: per-view class score maps from semantic segmentation networks
# (ONNX through OpenCV DNN), model description files, imports of other
# tools' label images and score maps, and segmentation metrics.
list(APPEND SEMREC_MVS_SOURCES
  scores/class_scores.cc
  scores/model_description.cc
  scores/score_maps.cc
  scores/segmentation_eval.cc
  scores/segmentation_network.cc)
list(APPEND SEMREC_MVS_HEADERS
  scores/class_scores.h
  scores/model_description.h
  scores/score_maps.h
  scores/segmentation_eval.h
  scores/segmentation_network.h)
