#include "engine/dataset/middlebury.h"

#include <cmath>
#include <map>
#include <string>

#include <Eigen/SVD>
#include <fmt/format.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/dataset/parse_util.h"
#include "engine/image/image_size.h"

namespace fs = std::filesystem;

namespace semrec {
namespace detail {

bool IsRotation(const Eigen::Matrix3d& r) {
  return r.allFinite() && (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-4 &&
         r.determinant() > 0;
}

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& r) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

std::uint32_t InternPinholeCamera(Dataset* dataset, const Camera& camera) {
  for (const auto& [id, c] : dataset->cameras)
    if (c == camera) return id;
  const std::uint32_t id = dataset->cameras.empty() ? 1 : dataset->cameras.rbegin()->first + 1;
  dataset->cameras.emplace(id, camera);
  return id;
}

}  // namespace detail

namespace {

// "<prefix>_ang.txt" next to "<prefix>_par.txt": "lat lon name" per line.
// Optional: an unreadable or malformed file yields no latitudes.
std::map<std::string, double> ReadLatitudes(const fs::path& par_file) {
  std::map<std::string, double> out;
  std::string name = par_file.filename().string();
  if (name.size() < 8) return out;
  name.replace(name.size() - 8, 8, "_ang.txt");
  const fs::path ang = par_file.parent_path() / name;
  if (!fs::is_regular_file(ang)) return out;
  const std::string text = ReadFileToString(ang);
  for (std::string_view line : detail::SplitLines(text)) {
    const auto tokens = detail::SplitWhitespace(line);
    if (tokens.size() != 3) continue;
    try {
      out[std::string(tokens[2])] = std::stod(std::string(tokens[0]));
    } catch (const std::exception&) {
      return {};
    }
  }
  return out;
}

}  // namespace

Dataset ReadMiddlebury(const fs::path& par_file) {
  const std::string text = ReadFileToString(par_file);
  const auto lines = detail::SplitLines(text);
  Dataset d;
  d.source = par_file;
  d.source_format = "middlebury";
  d.scale_known = true;  // the cameras are in metres
  d.image_dir = par_file.parent_path();
  size_t i = 0;
  while (i < lines.size() && detail::Trim(lines[i]).empty()) ++i;
  if (i == lines.size()) throw FormatError(par_file, "empty file: expected the number of views");
  const detail::TextLine count_line(par_file, i + 1, lines[i]);
  if (count_line.tokens.size() != 1) count_line.Fail("expected the number of views alone");
  const std::uint64_t count = count_line.Unsigned(count_line.tokens[0], "number of views", 1000000);
  bool turned_warning = false;
  const std::map<std::string, double> latitude = ReadLatitudes(par_file);
  for (++i; i < lines.size(); ++i) {
    const detail::TextLine line(par_file, i + 1, lines[i]);
    if (line.tokens.empty()) continue;
    if (line.tokens.size() != 22)
      line.Fail(fmt::format("expected 22 values (name, K 3x3, R 3x3, t 3), found {}", line.tokens.size()));
    double v[21];
    for (int k = 0; k < 21; ++k)
      v[k] = line.Double(line.tokens[static_cast<size_t>(k) + 1], fmt::format("value {}", k + 2));
    Eigen::Matrix3d kmat, r;
    kmat << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
    r << v[9], v[10], v[11], v[12], v[13], v[14], v[15], v[16], v[17];
    const Eigen::Vector3d t(v[18], v[19], v[20]);
    if (kmat(0, 1) != 0.0) line.Fail(fmt::format("K has skew k12 = {}; semrec cameras have none", kmat(0, 1)));
    if (kmat(1, 0) != 0 || kmat(2, 0) != 0 || kmat(2, 1) != 0 || std::abs(kmat(2, 2) - 1.0) > 1e-12)
      line.Fail("K must be [fx 0 cx; 0 fy cy; 0 0 1]");
    if (!detail::IsRotation(r)) line.Fail("R is not a rotation matrix (orthonormal, det +1)");
    View view;
    view.image_id = static_cast<std::uint32_t>(d.views.size() + 1);
    view.name = std::string(line.tokens[0]);
    view.image_path = d.image_dir / view.name;
    const ImageSize size = ReadImageSize(view.image_path);
    double fx = kmat(0, 0), fy = kmat(1, 1);
    double cx = kmat(0, 2) + kIntegerPixelCentreOffset, cy = kmat(1, 2) + kIntegerPixelCentreOffset;
    Eigen::Matrix3d rot = detail::NearestRotation(r);
    Eigen::Vector3d trans = t;
    const double w = size.width, h = size.height;
    const double off_as_is = std::abs(cx - w / 2) / w + std::abs(cy - h / 2) / h;
    const double off_turned = std::abs(cx - h / 2) / h + std::abs(cy - w / 2) / w;
    if (size.width != size.height && off_turned * 3 < off_as_is) {
      // The image is the calibration frame turned by 90 degrees; which way
      // follows the gantry's latitude (see middlebury.h).
      const auto lat = latitude.find(view.name);
      const bool clockwise = lat != latitude.end() && lat->second > 0;
      if (!turned_warning) {
        SEMREC_LOG_WARN("{}: images are {}x{} but calibrated as {}x{}; turning the cameras to the images",
                        par_file.string(), size.width, size.height, size.height, size.width);
        turned_warning = true;
      }
      Eigen::Matrix3d turn;
      double new_cx = 0, new_cy = 0;
      if (clockwise) {  // image (x', y') = (w - y, x): camera (X', Y') = (-Y, X)
        turn << 0, -1, 0, 1, 0, 0, 0, 0, 1;
        new_cx = w - cy;
        new_cy = cx;
      } else {  // image (x', y') = (y, h - x): camera (X', Y') = (Y, -X)
        turn << 0, 1, 0, -1, 0, 0, 0, 0, 1;
        new_cx = cy;
        new_cy = h - cx;
      }
      rot = turn * rot;
      trans = turn * trans;
      std::swap(fx, fy);
      cx = new_cx;
      cy = new_cy;
    }
    Camera cam;
    try {
      cam = Camera::Create(CameraModel::kPinhole, size.width, size.height, {fx, fy, cx, cy});
    } catch (const ValueError& e) {
      line.Fail(e.what());
    }
    view.camera_id = detail::InternPinholeCamera(&d, cam);
    view.cam_from_world = Rigid3d::FromRt(rot, trans);
    d.views.push_back(std::move(view));
  }
  if (d.views.size() != count)
    throw FormatError(par_file, fmt::format("the first line says {} views, the file has {}", count, d.views.size()));
  return d;
}

void WriteMiddlebury(const Dataset& d, const fs::path& par_file) {
  std::string out = fmt::format("{}\n", d.views.size());
  for (const View& v : d.views) {
    const Camera& c = d.CameraOf(v);
    if (c.HasDistortion())
      throw ValueError(fmt::format("cannot write view '{}' to {}: camera model {} has distortion", v.name,
                                   par_file.string(), CameraModelName(c.model)));
    const Eigen::Matrix3d r = v.cam_from_world.RotationMatrix();
    const Eigen::Vector3d& t = v.cam_from_world.translation;
    out += v.name;
    const double k[9] = {c.FocalX(), 0, c.PrincipalX() - kIntegerPixelCentreOffset,
                         0, c.FocalY(), c.PrincipalY() - kIntegerPixelCentreOffset, 0, 0, 1};
    for (double x : k) out += fmt::format(" {:.17g}", x);
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) out += fmt::format(" {:.17g}", r(row, col));
    for (int k2 = 0; k2 < 3; ++k2) out += fmt::format(" {:.17g}", t[k2]);
    out += '\n';
  }
  WriteTextFileAtomically(par_file, out);
}

}  // namespace semrec
