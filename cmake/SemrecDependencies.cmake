# Every third-party library semrec uses, as imported targets (Debian bookworm
# packages installed by scripts/setup). docs/dependencies.md says why each one.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED CONFIG)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenEXR 3 REQUIRED CONFIG)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs dnn calib3d)
# COLMAP's feature database is SQLite (mvs/sfm/colmap_database.h).
find_package(SQLite3 REQUIRED)
# Debian ships OpenVDB's FindOpenVDB.cmake but no config package. Its folder
# also holds FindTBB/FindOpenEXR modules that would shadow the config packages
# found above, so it joins the module path only now.
list(APPEND CMAKE_MODULE_PATH "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB")
find_package(OpenVDB REQUIRED)
# Ray casting of the synthetic datasets (engine/synth) and mesh import for
# `semrec synth --mesh` (OBJ/PLY/OFF/AC3D); both private to the engine.
find_package(embree 3 REQUIRED CONFIG)
find_package(assimp REQUIRED CONFIG)

if(SEMREC_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SEMREC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# OpenCV's CMake package predates imported-target-only usage: wrap it.
if(NOT TARGET semrec_opencv)
  add_library(semrec_opencv INTERFACE)
  target_link_libraries(semrec_opencv INTERFACE opencv_core opencv_imgproc opencv_imgcodecs)
  target_include_directories(semrec_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
  install(TARGETS semrec_opencv EXPORT semrecTargets)
  # The DNN module (ONNX networks, mvs/scores) only where it is used.
  add_library(semrec_opencv_dnn INTERFACE)
  target_link_libraries(semrec_opencv_dnn INTERFACE semrec_opencv opencv_dnn)
  install(TARGETS semrec_opencv_dnn EXPORT semrecTargets)
  # Two-view geometry (the fundamental matrix RANSAC of mvs/sfm).
  add_library(semrec_opencv_calib3d INTERFACE)
  target_link_libraries(semrec_opencv_calib3d INTERFACE semrec_opencv opencv_calib3d)
  install(TARGETS semrec_opencv_calib3d EXPORT semrecTargets)
endif()
