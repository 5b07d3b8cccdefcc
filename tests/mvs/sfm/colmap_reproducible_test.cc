// The whole reproducible SfM path with the real COLMAP 3.8 binary on real
// photos (the 11 Sceaux castle photos, SIFT on 640 px). Skipped when `colmap` is not in PATH
// (scripts/setup installs it) or ../shared/data is absent. semrec's
// synthetic renders do not serve here: their procedural textures give SIFT
// too few verified pairs for COLMAP's mapper (tried: 8 to 24 orbit or
// street views, 320x240 and 640x480; COLMAP's own matcher finds as few),
// and 12 consecutive CamVid frames do not register with either matcher.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include "engine/core/atomic_file.h"
#include "engine/dataset/colmap_model.h"
#include "mvs/sfm/colmap_runner.h"
#include "mvs/sfm/subprocess.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {
namespace fs = std::filesystem;

bool ColmapInPath() { return RunProcess({"colmap", "help"}, [](const std::string&) {}).exit_code == 0; }

TEST(ColmapReproducible, SamePosesForAnyThreadCount) {
  if (!ColmapInPath()) GTEST_SKIP() << "the colmap binary is not in PATH (scripts/setup installs it)";
  SEMREC_REQUIRE_SHARED_DATA("sceaux_castle/images");
  testing::ScratchDir dir;
  const fs::path photos = testing::SharedDataDir() / "sceaux_castle" / "images";

  auto poses = [&](const std::string& ws, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    ColmapOptions o;
    o.num_threads = threads;
    o.max_image_size_px = 640;
    ColmapRunner colmap(dir / ws, photos, o);
    colmap.ExtractFeatures();
    colmap.MatchFeatures();
    return colmap.Map();  // the undistorter only resamples the photos
  };
  const fs::path one = poses("ws1", 1), two = poses("ws2", 2);
  EXPECT_EQ(ReadColmapModel(one).views.size(), 11u);
  EXPECT_EQ(ReadFileToString(dir / "ws1" / "matches.txt"), ReadFileToString(dir / "ws2" / "matches.txt"));
  for (const char* file : {"cameras.bin", "images.bin", "points3D.bin"})
    EXPECT_EQ(ReadFileToString(one / file), ReadFileToString(two / file)) << file << " differs";
}

}  // namespace
}  // namespace semrec
