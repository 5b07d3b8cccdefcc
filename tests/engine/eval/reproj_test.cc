// reproj_miou: rendering a labelled volume into views (exact grid traversal
// against a closed-form ray-box test), the GT volume of a synthetic dataset
// into its own views, a relabeled class, CamVid's label images with the
// 5-class mapping (skips without ../shared), and bad inputs.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/dataset/load_dataset.h"
#include "engine/dataset/semrec_dataset.h"
#include "engine/eval/eval.h"
#include "engine/eval/reproj.h"
#include "engine/image/label_png_io.h"
#include "engine/synth/synth.h"
#include "engine/synth/trajectory.h"
#include "engine/volume/volume_io.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;

// Ray-box slab test: does origin + t dir (t >= 0) meet the closed box?
bool RayHitsBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::AlignedBox3d& b) {
  double t0 = 0, t1 = 1e300;
  for (int k = 0; k < 3; ++k) {
    const double ta = (b.min()[k] - o[k]) / d[k], tb = (b.max()[k] - o[k]) / d[k];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  return t0 <= t1;
}

TEST(ReprojRender, FirstOccupiedVoxelMatchesRayBoxTest) {
  GridSpec spec;
  spec.voxel_size_m = 0.3;
  spec.origin_m = Eigen::Vector3d(-2.95, -3.05, 0.15);
  spec.dims = Eigen::Vector3i(20, 21, 12);
  std::vector<std::int32_t> dense(static_cast<size_t>(spec.num_voxels()), 0);
  // Label 2 in voxels [5, 13) x [6, 11) x [2, 9), label 3 in one voxel behind it.
  const Eigen::Vector3i lo(5, 6, 2), hi(13, 11, 9);
  for (int z = lo.z(); z < hi.z(); ++z)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int x = lo.x(); x < hi.x(); ++x) dense[static_cast<size_t>(spec.LinearIndex({x, y, z}))] = 2;
  const Eigen::AlignedBox3d box(spec.IndexToWorld(lo.cast<double>() - Eigen::Vector3d::Constant(0.5)),
                                spec.IndexToWorld(hi.cast<double>() - Eigen::Vector3d::Constant(0.5)));
  const Camera cam = Camera::Create(CameraModel::kPinhole, 90, 70, {60.0, 61.0, 44.3, 35.1});
  int hits = 0, misses = 0;
  for (const Eigen::Vector3d& eye : {Eigen::Vector3d(9.1, -7.3, 4.2), Eigen::Vector3d(-1.3, 0.2, 1.6),
                                     Eigen::Vector3d(0.4, 9.7, 11.9)}) {
    const Rigid3d pose = LookAt(eye, {0.1, -0.2, 1.4});
    const LabelImage img = RenderVolumeLabels(dense, spec, cam, pose);
    const Eigen::Matrix3d world_from_cam = pose.RotationMatrix().transpose();
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const Eigen::Vector3d d = world_from_cam * cam.Unproject(Eigen::Vector2d(x + 0.5, y + 0.5));
        const bool hit = RayHitsBox(eye, d, box);
        ASSERT_EQ(img.at(x, y), hit ? 2 : 0) << "pixel " << x << " " << y;
        (hit ? hits : misses)++;
      }
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 2000);
}

SynthOptions SmallTown(const fs::path& out) {
  SynthOptions o;
  o.out_dir = out;
  o.seed = 2;
  o.voxel_size_m = 0.1;
  o.town.blocks_x = 1;
  o.town.blocks_y = 1;
  o.cameras.street_views = 2;
  o.cameras.orbit_views = 2;
  o.cameras.aerial_views = 1;
  o.cameras.width_px = 64;
  o.cameras.height_px = 48;
  return o;
}

// Pixels of `rendered` that differ from `truth` and have no other label
// within `radius_px` in `truth` (i.e. mismatches away from label boundaries).
std::int64_t MismatchesAwayFromBoundaries(const LabelImage& truth, const LabelImage& rendered,
                                          int radius_px) {
  std::int64_t n = 0;
  for (int y = 0; y < truth.height; ++y)
    for (int x = 0; x < truth.width; ++x) {
      if (truth.at(x, y) == rendered.at(x, y)) continue;
      bool boundary = false;
      for (int dy = -radius_px; dy <= radius_px && !boundary; ++dy)
        for (int dx = -radius_px; dx <= radius_px && !boundary; ++dx) {
          const int xx = std::clamp(x + dx, 0, truth.width - 1), yy = std::clamp(y + dy, 0, truth.height - 1);
          boundary = truth.at(xx, yy) != truth.at(x, y);
        }
      n += boundary ? 0 : 1;
    }
  return n;
}

// The GT volume seen from the views it was rendered for: only pixels whose
// ray passes within about a voxel of a label boundary can disagree. Voxels
// are 0.1 m; the town has no cars or poles here (poles are 0.18 m thick, so
// at this voxel size most of their pixels are boundary pixels).
TEST(ReprojEval, GtVolumeIntoItsOwnViewsIsNearlyPerfect) {
  testing::ScratchDir dir;
  SynthOptions o = SmallTown(dir / "d");
  o.town.clutter_per_side = 0;
  RunSynth(o);
  const LabeledVolume gt = LoadVolume(o.out_dir / "gt_labels.vdb");
  ReprojOptions ro;
  ro.views = o.out_dir;
  const ReprojReport r = EvaluateReprojection(gt, ro);
  EXPECT_EQ(r.num_views, 5);
  EXPECT_EQ(r.num_pixels, 5 * 64 * 48);
  EXPECT_EQ(r.class_names, (std::vector<std::string>{"free", "ground", "building", "vegetation", "clutter"}));
  EXPECT_FALSE(r.iou[4].has_value());  // no clutter anywhere: not in the mean
  EXPECT_GE(r.miou, 0.97);
  EXPECT_GE(r.pixel_accuracy, 0.98);
  // Every mismatch is a boundary pixel.
  const Dataset d = LoadDataset(o.out_dir);
  const std::vector<std::int32_t> dense = gt.ToDenseLabels();
  for (const View& v : d.views)
    EXPECT_EQ(MismatchesAwayFromBoundaries(
                  ReadLabelPng(v.labels_path),
                  RenderVolumeLabels(dense, gt.spec(), d.CameraOf(v), v.cam_from_world), 2),
              0)
        << v.name;

  // Relabel vegetation as building: occupancy is unchanged, so every ray
  // stops in the same voxel and the new confusion is the old one with the
  // vegetation column moved into the building column.
  std::vector<std::int32_t> relabeled_dense = dense;
  const int veg = gt.labels().Find("vegetation"), building = gt.labels().Find("building");
  for (auto& l : relabeled_dense)
    if (l == veg) l = building;
  const LabeledVolume relabeled = LabeledVolume::FromDense(gt.spec(), relabeled_dense, gt.labels(), {});
  const ReprojReport m = EvaluateReprojection(relabeled, ro);
  ReprojReport predicted = r;
  for (auto& row : predicted.confusion) {
    row[2] += row[3];
    row[3] = 0;
  }
  FinishReprojReport(&predicted);
  EXPECT_EQ(m.confusion, predicted.confusion);
  EXPECT_DOUBLE_EQ(m.miou, predicted.miou);
  EXPECT_EQ(m.iou[3], 0.0);
  EXPECT_LT(m.miou, r.miou - 0.15);
  // Every other view, with the renders written as pictures: each one reads
  // back (through the label colours) as the render itself.
  ro.view_stride = 2;
  ro.renders_dir = dir / "renders";
  EXPECT_EQ(EvaluateReprojection(gt, ro).num_views, 3);
  const std::vector<LabelColor> colours = LabelColorTable(gt.labels());
  for (size_t i = 0; i < d.views.size(); ++i) {
    const View& v = d.views[i];
    const fs::path png = dir / "renders" / fs::path(v.name).replace_extension(".png");
    ASSERT_EQ(fs::exists(png), i % 2 == 0) << png;
    if (i % 2 != 0) continue;
    const LabelImage picture = ReadLabelColorPng(png, colours);
    EXPECT_EQ(picture.data, RenderVolumeLabels(dense, gt.spec(), d.CameraOf(v), v.cam_from_world).data) << v.name;
  }
}

// Photos have label images but no 3D ground truth: without --gt, eval
// computes reproj_miou alone, the same as with a GT volume, and reports
// nothing else. Without --gt and without views it refuses.
TEST(ReprojEval, WithoutGtOnlyTheReprojectionIsReported) {
  testing::ScratchDir dir;
  SynthOptions o = SmallTown(dir / "d");
  o.voxel_size_m = 0.25;
  RunSynth(o);
  EvalOptions with_gt;
  with_gt.gt = o.out_dir;
  with_gt.result = o.out_dir / "gt_labels.vdb";
  with_gt.reproj.views = o.out_dir;
  const EvalReport a = RunEval(with_gt);
  EvalOptions views_only = with_gt;
  views_only.gt.clear();
  views_only.json_out = dir / "eval.json";
  const EvalReport b = RunEval(views_only);
  ASSERT_TRUE(a.reproj && b.reproj);
  EXPECT_FALSE(b.has_gt);
  EXPECT_EQ(b.reproj->confusion, a.reproj->confusion);
  EXPECT_DOUBLE_EQ(b.reproj->miou, a.reproj->miou);
  const nlohmann::json j = nlohmann::json::parse(ReadFileToString(dir / "eval.json"));
  EXPECT_DOUBLE_EQ(j.at("reproj_miou").get<double>(), a.reproj->miou);
  EXPECT_FALSE(j.contains("f_score"));
  EXPECT_FALSE(j.contains("miou"));
  const std::string table = FormatEvalTable(b);
  EXPECT_NE(table.find("reproj_miou"), std::string::npos) << table;
  EXPECT_EQ(table.find("f_score"), std::string::npos) << table;

  views_only.reproj.views.clear();
  std::string why;
  EXPECT_FALSE(views_only.Check(&why));
  EXPECT_NE(why.find("gt is empty"), std::string::npos) << why;
}

// With cars and poles the deficit is still boundary pixels only.
TEST(ReprojEval, TownWithPolesMismatchesOnlyAtBoundaries) {
  testing::ScratchDir dir;
  SynthOptions o = SmallTown(dir / "d");
  o.voxel_size_m = 0.15;
  RunSynth(o);
  const LabeledVolume gt = LoadVolume(o.out_dir / "gt_labels.vdb");
  const Dataset d = LoadDataset(o.out_dir);
  const std::vector<std::int32_t> dense = gt.ToDenseLabels();
  for (const View& v : d.views)
    EXPECT_EQ(MismatchesAwayFromBoundaries(
                  ReadLabelPng(v.labels_path),
                  RenderVolumeLabels(dense, gt.spec(), d.CameraOf(v), v.cam_from_world), 2),
              0)
        << v.name;
}

TEST(ReprojEval, BadInputsNameTheFile) {
  testing::ScratchDir dir;
  SynthOptions o = SmallTown(dir / "d");
  o.voxel_size_m = 0.5;
  o.cameras.street_views = 1;
  o.cameras.orbit_views = 0;
  o.cameras.aerial_views = 0;
  RunSynth(o);
  const LabeledVolume gt = LoadVolume(o.out_dir / "gt_labels.vdb");
  ReprojOptions ro;
  ro.views = o.out_dir;
  ro.labels_dir = dir / "labels";
  fs::create_directories(ro.labels_dir);
  auto expect_message = [&](auto&& fn, const std::string& needle) {
    try {
      fn();
      ADD_FAILURE() << "no exception";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  // Missing label image.
  EXPECT_THROW(EvaluateReprojection(gt, ro), IoError);
  expect_message([&] { EvaluateReprojection(gt, ro); }, "street_000.png");
  // Wrong size.
  WriteLabelPng(ro.labels_dir / "street_000.png", LabelImage(10, 10, 1));
  EXPECT_THROW(EvaluateReprojection(gt, ro), FormatError);
  expect_message([&] { EvaluateReprojection(gt, ro); }, "street_000.png");
  // An id the mapping does not list.
  WriteLabelPng(ro.labels_dir / "street_000.png", LabelImage(64, 48, 9));
  EXPECT_THROW(EvaluateReprojection(gt, ro), FormatError);
  expect_message([&] { EvaluateReprojection(gt, ro); }, "id 9");
  // Bad options.
  ro.view_stride = 0;
  EXPECT_THROW(EvaluateReprojection(gt, ro), ValueError);
}

// CamVid's 12 ids mapped to 5 classes (issue 7), rendered from an all-free
// volume: every pixel renders free, so IoU(free) = sky pixels / evaluated
// pixels, the four occupied classes (present in the images) have IoU 0.
TEST(ReprojEval, CamVidAllFreeVolumeGivesSkyShare) {
  SEMREC_REQUIRE_SHARED_DATA("camvid_0016E5/colmap_sparse");
  testing::ScratchDir dir;
  LabelSet map = LabelSet::DefaultUrban();
  const char* names[12] = {"Sky", "Building", "Pole", "Road", "Pavement", "Tree", "SignSymbol",
                           "Fence", "Car", "Pedestrian", "Bicyclist", "Unlabelled"};
  const char* to[12] = {"sky", "building", "clutter", "ground", "ground", "vegetation", "clutter",
                        "clutter", "clutter", "clutter", "clutter", "ignore"};
  for (int id = 0; id < 12; ++id) {
    const std::string t = to[id];
    map.MapExternal({names[id], id,
                     t == "sky" ? ExternalTarget::kSky : t == "ignore" ? ExternalTarget::kIgnore : ExternalTarget::kLabel,
                     t == "sky" || t == "ignore" ? -1 : map.Find(t)});
  }
  map.Save(dir / "camvid.json");
  GridSpec spec;
  spec.dims = Eigen::Vector3i(4, 4, 4);
  const LabeledVolume empty(LabelSet::DefaultUrban(), spec);
  ReprojOptions ro;
  ro.views = testing::SharedDataDir() / "camvid_0016E5" / "colmap_sparse";
  ro.label_map = dir / "camvid.json";
  ro.view_stride = 25;
  const ReprojReport r = EvaluateReprojection(empty, ro);
  ASSERT_EQ(r.num_views, 5);
  // Independent count from the label PNGs of the same views.
  const Dataset d = LoadDataset(ro.views);
  std::int64_t sky = 0, evaluated = 0, ignored = 0;
  for (size_t i = 0; i < d.views.size(); i += 25) {
    const LabelImage l = ReadLabelPng(testing::SharedDataDir() / "camvid_0016E5" / "labels" /
                                      fs::path(d.views[i].name).replace_extension(".png"));
    for (std::uint16_t id : l.data) {
      if (id == 11) { ++ignored; continue; }
      ++evaluated;
      sky += id == 0;
    }
  }
  EXPECT_EQ(r.num_pixels, evaluated);
  EXPECT_EQ(r.num_ignored, ignored);
  ASSERT_TRUE(r.iou[0].has_value());
  EXPECT_DOUBLE_EQ(*r.iou[0], static_cast<double>(sky) / static_cast<double>(evaluated));
  EXPECT_DOUBLE_EQ(r.miou, *r.iou[0] / 5.0);
}

// Views given in another world frame (a photo workspace turns its input z-up):
// with the transform that maps them into the result's frame the rendering is
// that of the original views; without it the result is mostly missed.
TEST(ReprojEval, ViewsInAnotherFrameAreMappedIntoTheResult) {
  testing::ScratchDir dir;
  SynthOptions o = SmallTown(dir / "d");
  o.town.clutter_per_side = 0;
  RunSynth(o);
  const LabeledVolume gt = LoadVolume(o.out_dir / "gt_labels.vdb");
  ReprojOptions same;
  same.views = o.out_dir;
  const ReprojReport expected = EvaluateReprojection(gt, same);

  // aligned (the volume's frame) from input: a rotation about a skew axis and a shift.
  const Rigid3d aligned_from_input(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(4.0, -3.0, 1.5));
  Dataset moved = LoadDataset(o.out_dir);
  for (View& v : moved.views) v.cam_from_world = v.cam_from_world * aligned_from_input;
  for (SparsePoint& p : moved.points) p.xyz = aligned_from_input.Inverse() * p.xyz;
  WriteSemrecDataset(moved, dir / "moved");

  ReprojOptions mapped;
  mapped.views = dir / "moved";
  mapped.labels_dir = o.out_dir / "labels";
  mapped.label_map = dir / "labels.json";
  moved.labels.Save(mapped.label_map);
  mapped.result_from_views = aligned_from_input;
  const ReprojReport r = EvaluateReprojection(gt, mapped);
  ASSERT_EQ(r.num_pixels, expected.num_pixels);
  EXPECT_NEAR(r.miou, expected.miou, 2e-3);
  EXPECT_NEAR(r.pixel_accuracy, expected.pixel_accuracy, 2e-3);

  mapped.result_from_views.reset();
  EXPECT_LT(EvaluateReprojection(gt, mapped).pixel_accuracy, expected.pixel_accuracy - 0.1);
}

}  // namespace
}  // namespace semrec
