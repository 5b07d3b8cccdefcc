#include "engine/dataset/strecha.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/dataset/middlebury.h"
#include "engine/dataset/parse_util.h"
#include "engine/image/image_size.h"

namespace fs = std::filesystem;

namespace semrec {

void ReadStrechaCamera(const fs::path& file, Camera* camera, Rigid3d* cam_from_world) {
  const std::string text = ReadFileToString(file);
  std::vector<detail::TextLine> rows;
  const auto lines = detail::SplitLines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    detail::TextLine line(file, i + 1, lines[i]);
    if (!line.tokens.empty()) rows.push_back(std::move(line));
  }
  if (rows.size() != 9)
    throw FormatError(file, fmt::format("expected 9 non-empty rows (K 3, distortion 1, R 3, C 1, "
                                        "width height 1), found {}",
                                        rows.size()));
  auto row3 = [&](size_t r, const char* what) {
    if (rows[r].tokens.size() != 3)
      rows[r].Fail(fmt::format("{} row has {} values, expected 3", what, rows[r].tokens.size()));
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = rows[r].Double(rows[r].tokens[static_cast<size_t>(k)], what);
    return v;
  };
  Eigen::Matrix3d kmat, r;
  for (int i = 0; i < 3; ++i) kmat.row(i) = row3(static_cast<size_t>(i), "K").transpose();
  for (size_t k = 0; k < rows[3].tokens.size(); ++k)
    if (rows[3].Double(rows[3].tokens[k], "distortion") != 0.0)
      rows[3].Fail(fmt::format("distortion coefficient {} = {} is not 0; only undistorted Strecha "
                               "cameras are supported",
                               k, rows[3].tokens[k]));
  for (int i = 0; i < 3; ++i) r.row(i) = row3(static_cast<size_t>(4 + i), "R").transpose();
  const Eigen::Vector3d c = row3(7, "C");
  const detail::TextLine& size = rows[8];
  if (size.tokens.size() != 2) size.Fail("expected \"width height\"");
  const auto w = static_cast<int>(size.Unsigned(size.tokens[0], "width", INT32_MAX));
  const auto h = static_cast<int>(size.Unsigned(size.tokens[1], "height", INT32_MAX));
  if (kmat(0, 1) != 0.0) rows[0].Fail(fmt::format("K has skew {}; semrec cameras have none", kmat(0, 1)));
  if (kmat(1, 0) != 0 || kmat(2, 0) != 0 || kmat(2, 1) != 0 || std::abs(kmat(2, 2) - 1.0) > 1e-12)
    rows[0].Fail("K must be [fx 0 cx; 0 fy cy; 0 0 1]");
  if (!detail::IsRotation(r)) rows[4].Fail("R is not a rotation matrix (orthonormal, det +1)");
  try {
    *camera = Camera::Create(CameraModel::kPinhole, w, h,
                             {kmat(0, 0), kmat(1, 1), kmat(0, 2) + kIntegerPixelCentreOffset,
                              kmat(1, 2) + kIntegerPixelCentreOffset});
  } catch (const ValueError& e) {
    throw FormatError(file, e.what());
  }
  // R is camera-to-world: cam_from_world rotation is Rᵀ, translation −Rᵀ C.
  const Eigen::Matrix3d rt = detail::NearestRotation(r).transpose();
  *cam_from_world = Rigid3d::FromRt(rt, -(rt * c));
}

Dataset ReadStrecha(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw IoError(dir, "Strecha dataset folder does not exist");
  const fs::path camera_dir = fs::is_directory(dir / "gt_dense_cameras") ? dir / "gt_dense_cameras" : dir;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(camera_dir))
    if (entry.is_regular_file() && entry.path().extension() == ".camera") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw FormatError(camera_dir, "no *.camera files here");
  const std::vector<fs::path> image_dirs = {dir / "images", camera_dir,
                                            camera_dir.parent_path() / "images"};

  Dataset d;
  d.source = dir;
  d.source_format = "strecha";
  d.scale_known = true;  // the cameras are in metres
  for (const fs::path& file : files) {
    View view;
    view.image_id = static_cast<std::uint32_t>(d.views.size() + 1);
    view.name = file.stem().string();  // "0000.jpg.camera" -> "0000.jpg"
    Camera cam;
    ReadStrechaCamera(file, &cam, &view.cam_from_world);
    for (const fs::path& candidate : image_dirs) {
      if (fs::is_regular_file(candidate / view.name)) {
        view.image_path = candidate / view.name;
        if (d.image_dir.empty()) d.image_dir = candidate;
        break;
      }
    }
    if (!view.image_path.empty()) {
      const ImageSize size = ReadImageSize(view.image_path);
      if (size.width != cam.width || size.height != cam.height)
        throw FormatError(view.image_path,
                          fmt::format("image is {}x{} but its camera {} says {}x{}", size.width,
                                      size.height, file.string(), cam.width, cam.height));
    }
    view.camera_id = detail::InternPinholeCamera(&d, cam);
    d.views.push_back(std::move(view));
  }
  return d;
}

void WriteStrecha(const Dataset& d, const fs::path& dir) {
  for (const View& v : d.views) {
    const Camera& c = d.CameraOf(v);
    if (c.HasDistortion())
      throw ValueError(fmt::format("cannot write view '{}' as a Strecha camera: model {} has distortion",
                                   v.name, CameraModelName(c.model)));
    const Eigen::Matrix3d r = v.cam_from_world.RotationMatrix().transpose();  // camera-to-world
    const Eigen::Vector3d centre = v.cam_from_world.Center();
    std::string out;
    out += fmt::format("{:.17g} 0 {:.17g}\n", c.FocalX(), c.PrincipalX() - kIntegerPixelCentreOffset);
    out += fmt::format("0 {:.17g} {:.17g}\n", c.FocalY(), c.PrincipalY() - kIntegerPixelCentreOffset);
    out += "0 0 1\n0 0 0\n";
    for (int i = 0; i < 3; ++i) out += fmt::format("{:.17g} {:.17g} {:.17g}\n", r(i, 0), r(i, 1), r(i, 2));
    out += fmt::format("{:.17g} {:.17g} {:.17g}\n", centre.x(), centre.y(), centre.z());
    out += fmt::format("{} {}\n", c.width, c.height);
    WriteTextFileAtomically(dir / (v.name + ".camera"), out);
  }
}

}  // namespace semrec
