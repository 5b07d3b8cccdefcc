// Middlebury *_par.txt and Strecha *.camera readers and writers.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/dataset/middlebury.h"
#include "engine/dataset/strecha.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace semrec {
namespace {

using testing::ScratchDir;
using testing::SharedDataDir;
using testing::WriteBytes;

void WriteImage(const fs::path& path, int w, int h) {
  ASSERT_TRUE(cv::imwrite(path.string(), cv::Mat(h, w, CV_8UC3, cv::Scalar(10, 20, 30))));
}

Eigen::Matrix3d SampleR() {
  return Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1, -0.3).normalized()).toRotationMatrix();
}

std::string ParLine(const std::string& name, const Eigen::Matrix3d& k, const Eigen::Matrix3d& r,
                    const Eigen::Vector3d& t) {
  std::string s = name;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s += fmt::format(" {:.17g}", k(i, j));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s += fmt::format(" {:.17g}", r(i, j));
  for (int i = 0; i < 3; ++i) s += fmt::format(" {:.17g}", t[i]);
  return s + "\n";
}

// x_file = dehomog(P X) with P = K [R t].
Eigen::Vector2d ProjectP(const Eigen::Matrix3d& k, const Eigen::Matrix3d& r, const Eigen::Vector3d& t,
                         const Eigen::Vector3d& x) {
  const Eigen::Vector3d p = k * (r * x + t);
  return p.head<2>() / p.z();
}

template <typename E>
std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected exception";
  return "";
}

const Eigen::Matrix3d kK = (Eigen::Matrix3d() << 500, 0, 319.5, 0, 505, 239.5, 0, 0, 1).finished();

TEST(MiddleburyTest, ReadsPAsKRt) {
  ScratchDir dir;
  WriteImage(dir / "a.png", 640, 480);
  WriteImage(dir / "b.png", 640, 480);
  const Eigen::Vector3d t(0.1, -0.2, 2.0);
  WriteBytes(dir / "x_par.txt", "2\n" + ParLine("a.png", kK, SampleR(), t) +
                                    ParLine("b.png", kK, Eigen::Matrix3d::Identity(), -t));
  const Dataset d = ReadMiddlebury(dir / "x_par.txt");
  ASSERT_EQ(d.views.size(), 2u);
  ASSERT_EQ(d.cameras.size(), 1u);  // same K and size: one shared camera
  EXPECT_TRUE(d.scale_known);       // the cameras are in metres
  const Camera& cam = d.CameraOf(d.views[0]);
  EXPECT_EQ(cam.model, CameraModel::kPinhole);
  EXPECT_EQ(cam.width, 640);
  EXPECT_EQ(cam.height, 480);
  EXPECT_EQ(d.views[0].image_path, dir / "a.png");
  // semrec's K [R|t] equals the file's P up to the half-pixel convention shift.
  Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
  shift(0, 2) = shift(1, 2) = 0.5;
  Eigen::Matrix<double, 3, 4> p_file;
  p_file << kK * SampleR(), kK * t;
  const Eigen::Matrix<double, 3, 4> p_ours = cam.PinholeK() * d.views[0].cam_from_world.ToMatrix();
  EXPECT_LT((p_ours - shift * p_file).cwiseAbs().maxCoeff(), 1e-9);
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.3, 0.1, 1.0), Eigen::Vector3d(-0.5, 0.2, 0.4)}) {
    const Eigen::Vector2d expected = ProjectP(kK, SampleR(), t, x) + Eigen::Vector2d(0.5, 0.5);
    EXPECT_LT((cam.Project(d.views[0].cam_from_world * x) - expected).norm(), 1e-9);
  }
}

TEST(MiddleburyTest, WriteReadRoundTrip) {
  ScratchDir dir;
  WriteImage(dir / "a.png", 640, 480);
  WriteBytes(dir / "x_par.txt", "1\n" + ParLine("a.png", kK, SampleR(), {1, 2, 3}));
  const Dataset d = ReadMiddlebury(dir / "x_par.txt");
  WriteMiddlebury(d, dir / "y_par.txt");
  const Dataset again = ReadMiddlebury(dir / "y_par.txt");
  EXPECT_EQ(again.cameras, d.cameras);
  EXPECT_LT((again.views[0].cam_from_world.ToMatrix() - d.views[0].cam_from_world.ToMatrix()).norm(), 1e-14);
}

TEST(MiddleburyTest, TurnsCamerasToPortraitImages) {
  ScratchDir dir;
  WriteImage(dir / "a.png", 480, 640);  // the calibration (kK) is for 640x480
  const Eigen::Vector3d t(0.1, -0.2, 2.0);
  WriteBytes(dir / "x_par.txt", "1\n" + ParLine("a.png", kK, SampleR(), t));
  const Dataset d = ReadMiddlebury(dir / "x_par.txt");
  const Camera& cam = d.CameraOf(d.views[0]);
  EXPECT_EQ(cam.width, 480);
  EXPECT_EQ(cam.height, 640);
  const Eigen::Vector3d x(0.3, 0.1, 1.0);
  const Eigen::Vector2d calib = ProjectP(kK, SampleR(), t, x) + Eigen::Vector2d(0.5, 0.5);
  const Eigen::Vector2d px = cam.Project(d.views[0].cam_from_world * x);
  EXPECT_NEAR(px.x(), calib.y(), 1e-9);  // no _ang.txt: counter-clockwise
  EXPECT_NEAR(px.y(), 640.0 - calib.x(), 1e-9);
  // A positive latitude in x_ang.txt turns it clockwise.
  WriteBytes(dir / "x_ang.txt", "82.17 10.0 a.png\n");
  const Dataset cw = ReadMiddlebury(dir / "x_par.txt");
  const Eigen::Vector2d px_cw = cw.CameraOf(cw.views[0]).Project(cw.views[0].cam_from_world * x);
  EXPECT_NEAR(px_cw.x(), 480.0 - calib.y(), 1e-9);
  EXPECT_NEAR(px_cw.y(), calib.x(), 1e-9);
}

TEST(MiddleburyTest, BadInputNamesFileAndLine) {
  ScratchDir dir;
  WriteImage(dir / "a.png", 640, 480);
  const fs::path par = dir / "x_par.txt";
  const std::string good = ParLine("a.png", kK, SampleR(), {1, 2, 3});
  Eigen::Matrix3d skew = kK;
  skew(0, 1) = 0.5;
  struct Case {
    std::string text, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"2\n" + good, "says 2 views"},
           {"1\na.png 1 2 3\n", "line 2: expected 22 values"},
           {"1\n" + ParLine("a.png", skew, SampleR(), {1, 2, 3}), "skew"},
           {"1\n" + ParLine("a.png", kK, 2.0 * SampleR(), {1, 2, 3}), "not a rotation"},
           {"x\n", "line 1"},
       }) {
    WriteBytes(par, c.text);
    const std::string what = Message<FormatError>([&] { ReadMiddlebury(par); });
    EXPECT_NE(what.find(par.string()), std::string::npos) << what;
    EXPECT_NE(what.find(c.expect), std::string::npos) << what;
  }
  std::string nan_line = good;
  nan_line.replace(nan_line.find(" 500"), 4, " nan");
  WriteBytes(par, "1\n" + nan_line);
  EXPECT_NE(Message<FormatError>([&] { ReadMiddlebury(par); }).find("not finite"), std::string::npos);
  WriteBytes(par, "1\n" + ParLine("missing.png", kK, SampleR(), {1, 2, 3}));
  EXPECT_NE(Message<IoError>([&] { ReadMiddlebury(par); }).find("missing.png"), std::string::npos);
}

TEST(MiddleburyTest, TempleRingProjectsTheTempleIntoEveryView) {
  SEMREC_REQUIRE_SHARED_DATA("templeRing/templeR_par.txt");
  const Dataset d = ReadMiddlebury(SharedDataDir() / "templeRing/templeR_par.txt");
  ASSERT_EQ(d.views.size(), 47u);
  // The tight bounding box of README.txt.
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.023121, -0.038009, -0.091940),
                                Eigen::Vector3d(0.078626, 0.121636, -0.017395));
  for (const View& v : d.views) {
    const Camera& cam = d.CameraOf(v);
    ASSERT_EQ(cam.width, 480);
    ASSERT_EQ(cam.height, 640);
    Eigen::AlignedBox2d rect;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
      const Eigen::Vector3d pc = v.cam_from_world * corner;
      ASSERT_GT(pc.z(), 0) << v.name;
      rect.extend(cam.Project(pc));
    }
    rect.min().array() -= 8;
    rect.max().array() += 8;
    // The same box turned the other way (180 degrees from ours): a wrong turn.
    const Eigen::Vector2d size(cam.width, cam.height);
    const Eigen::AlignedBox2d wrong(size - rect.max(), size - rect.min());
    // The bright plaster temple lies inside the projected box; the background is dark.
    const cv::Mat image = cv::imread(v.image_path.string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(image.empty()) << v.image_path;
    size_t inside = 0, outside = 0, outside_wrong = 0;
    for (int y = 0; y < image.rows; ++y) {
      for (int x = 0; x < image.cols; ++x) {
        if (image.at<unsigned char>(y, x) <= 110) continue;
        const Eigen::Vector2d px(x + 0.5, y + 0.5);
        (rect.contains(px) ? inside : outside)++;
        outside_wrong += wrong.contains(px) ? 0 : 1;
      }
    }
    EXPECT_GT(inside, 2000u) << v.name;
    EXPECT_LT(outside * 2, outside_wrong) << v.name;
    EXPECT_LT(static_cast<double>(outside), 0.2 * static_cast<double>(inside + outside)) << v.name;
  }
}

std::string CameraFile(const Eigen::Matrix3d& k, const std::string& dist, const Eigen::Matrix3d& r,
                       const Eigen::Vector3d& c, int w, int h) {
  std::string s;
  for (int i = 0; i < 3; ++i) s += fmt::format("{} {} {} \n", k(i, 0), k(i, 1), k(i, 2));
  s += dist + "\n";
  for (int i = 0; i < 3; ++i) s += fmt::format("{:.17g} {:.17g} {:.17g} \n", r(i, 0), r(i, 1), r(i, 2));
  s += fmt::format("{} {} {} \n{} {}", c.x(), c.y(), c.z(), w, h);
  return s;
}

TEST(StrechaTest, ReadsCameraToWorldRotationAndCentre) {
  ScratchDir dir;
  fs::create_directories(dir / "gt_dense_cameras");
  fs::create_directories(dir / "images");
  WriteImage(dir / "images" / "0000.jpg", 640, 480);
  const Eigen::Vector3d c(-7.28, -7.57, 0.20);
  WriteBytes(dir / "gt_dense_cameras/0000.jpg.camera", CameraFile(kK, "0 0 0", SampleR(), c, 640, 480));
  const Dataset d = ReadStrecha(dir.path());
  ASSERT_EQ(d.views.size(), 1u);
  EXPECT_TRUE(d.scale_known);  // the cameras are in metres
  const View& v = d.views[0];
  EXPECT_EQ(v.name, "0000.jpg");
  EXPECT_EQ(v.image_path, dir / "images" / "0000.jpg");
  EXPECT_LT((v.cam_from_world * c).norm(), 1e-12);  // the centre maps to the camera origin
  EXPECT_LT((v.cam_from_world.Center() - c).norm(), 1e-12);
  const Camera& cam = d.CameraOf(v);
  const Eigen::Vector3d x(1.0, 2.0, -3.0);
  const Eigen::Vector3d p = kK * SampleR().transpose() * (x - c);  // x ~ K Rᵀ (X − C)
  EXPECT_LT((cam.Project(v.cam_from_world * x) - (p.head<2>() / p.z() + Eigen::Vector2d(0.5, 0.5))).norm(),
            1e-9);
  WriteStrecha(d, dir / "out");
  const Dataset again = ReadStrecha(dir / "out");
  EXPECT_EQ(again.cameras, d.cameras);
  EXPECT_LT((again.views[0].cam_from_world.ToMatrix() - v.cam_from_world.ToMatrix()).norm(), 1e-12);
}

TEST(StrechaTest, BadInput) {
  ScratchDir dir;
  const fs::path f = dir / "0000.jpg.camera";
  WriteBytes(f, CameraFile(kK, "0.1 0 0", SampleR(), {0, 0, 0}, 640, 480));
  std::string what = Message<FormatError>([&] { ReadStrecha(dir.path()); });
  EXPECT_NE(what.find(f.string() + ": line 4"), std::string::npos) << what;
  EXPECT_NE(what.find("distortion"), std::string::npos) << what;
  WriteBytes(f, CameraFile(kK, "0 0 0", SampleR(), {0, 0, 0}, 640, 480).substr(0, 40));
  what = Message<FormatError>([&] { ReadStrecha(dir.path()); });
  EXPECT_NE(what.find("expected 9 non-empty rows"), std::string::npos) << what;
  WriteBytes(f, CameraFile(kK, "0 0 0", SampleR(), {0, 0, 0}, 640, 480));
  WriteImage(dir / "0000.jpg", 320, 240);  // disagrees with the camera's 640x480
  what = Message<FormatError>([&] { ReadStrecha(dir.path()); });
  EXPECT_NE(what.find("0000.jpg"), std::string::npos) << what;
  EXPECT_NE(what.find("320x240"), std::string::npos) << what;
  fs::remove(f);
  EXPECT_THROW(ReadStrecha(dir.path()), FormatError);
}

TEST(StrechaTest, FountainCamerasSeeTheSceneCentre) {
  SEMREC_REQUIRE_SHARED_DATA("fountain-P11/gt_dense_cameras");
  const Dataset d = ReadStrecha(SharedDataDir() / "fountain-P11");
  ASSERT_EQ(d.views.size(), 11u);
  // The point closest to all optical axes (least squares).
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const View& v : d.views) {
    const Camera& cam = d.CameraOf(v);
    EXPECT_EQ(cam.width, 3072);
    EXPECT_EQ(cam.height, 2048);
    EXPECT_FALSE(v.image_path.empty());
    const Eigen::Vector3d axis = v.cam_from_world.rotation.conjugate() * Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() - axis * axis.transpose();
    a += m;
    b += m * v.cam_from_world.Center();
  }
  const Eigen::Vector3d centre = a.ldlt().solve(b);
  for (const View& v : d.views) {
    const Eigen::Vector3d pc = v.cam_from_world * centre;
    ASSERT_GT(pc.z(), 0) << v.name;
    const Eigen::Vector2d px = d.CameraOf(v).Project(pc);
    EXPECT_GT(px.x(), 0) << v.name;
    EXPECT_LT(px.x(), 3072) << v.name;
    EXPECT_GT(px.y(), 0) << v.name;
    EXPECT_LT(px.y(), 2048) << v.name;
  }
}

}  // namespace
}  // namespace semrec
