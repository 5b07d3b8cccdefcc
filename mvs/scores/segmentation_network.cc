#include "mvs/scores/segmentation_network.h"

#include <fmt/format.h>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/errors.h"
#include "mvs/scores/class_scores.h"

namespace semrec {

namespace fs = std::filesystem;

struct SegmentationNetwork::Impl {
  ModelDescription model;
  fs::path network_file;
  cv::dnn::Net net;

  FloatImage RunBgr(const cv::Mat& bgr);
};

FloatImage SegmentationNetwork::Impl::RunBgr(const cv::Mat& bgr) {
  const int w = model.input_width, h = model.input_height;
  // As ESPNet's own test script: normalise the float image, then resize it.
  cv::Mat f;
  bgr.convertTo(f, CV_32FC3);
  const cv::Scalar mean_bgr = model.channel_order == ChannelOrder::kBgr
                                  ? cv::Scalar(model.mean[0], model.mean[1], model.mean[2])
                                  : cv::Scalar(model.mean[2], model.mean[1], model.mean[0]);
  const cv::Scalar std_bgr = model.channel_order == ChannelOrder::kBgr
                                 ? cv::Scalar(model.stddev[0], model.stddev[1], model.stddev[2])
                                 : cv::Scalar(model.stddev[2], model.stddev[1], model.stddev[0]);
  cv::subtract(f, mean_bgr, f);
  cv::divide(f, std_bgr, f, model.scale);
  if (f.cols != w || f.rows != h) {
    const bool shrink = w <= f.cols && h <= f.rows;
    cv::resize(f, f, cv::Size(w, h), 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  // NCHW planes in the network's channel order.
  const int blob_size[4] = {1, 3, h, w};
  cv::Mat blob(4, blob_size, CV_32F);
  for (int p = 0; p < 3; ++p) {
    const int src = model.channel_order == ChannelOrder::kBgr ? p : 2 - p;
    float* plane = blob.ptr<float>(0, p);
    for (int y = 0; y < h; ++y) {
      const cv::Vec3f* row = f.ptr<cv::Vec3f>(y);
      for (int x = 0; x < w; ++x) plane[static_cast<size_t>(y) * w + x] = row[x][src];
    }
  }
  cv::Mat out;
  try {
    net.setInput(blob);
    out = net.forward();
  } catch (const cv::Exception& e) {
    throw FormatError(network_file, fmt::format("OpenCV DNN forward pass failed: {}", e.what()));
  }
  const int classes = static_cast<int>(model.classes.size());
  if (out.dims != 4 || out.size[0] != 1 || out.size[1] != classes || out.type() != CV_32F)
    throw FormatError(network_file,
                      fmt::format("network output is not 1x{}xHxW float (dims {}, channels {}); "
                                  "the description lists {} classes",
                                  classes, out.dims, out.dims >= 2 ? out.size[1] : 0, classes));
  const int oh = out.size[2], ow = out.size[3];
  std::vector<std::string> names;
  for (const auto& c : model.classes) names.push_back(c.name);
  FloatImage scores(ow, oh, std::move(names));
  for (int k = 0; k < classes; ++k) {
    const float* plane = out.ptr<float>(0, k);
    for (size_t i = 0; i < static_cast<size_t>(ow) * oh; ++i)
      scores.data[i * classes + k] = plane[i];
  }
  if (model.outputs_logits) scores = Softmax(scores);
  return ResizeScores(scores, bgr.cols, bgr.rows);
}

SegmentationNetwork::SegmentationNetwork(ModelDescription model, const fs::path& network_file)
    : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!model.Check(&why))
    throw ValueError(fmt::format("model description '{}': {}", model.name, why));
  impl_->model = std::move(model);
  impl_->network_file = network_file;
  if (!fs::is_regular_file(network_file)) throw IoError(network_file, "network file does not exist");
  try {
    impl_->net = cv::dnn::readNetFromONNX(network_file.string());
  } catch (const cv::Exception& e) {
    throw FormatError(network_file, fmt::format("OpenCV cannot load the ONNX network: {}", e.what()));
  }
  if (impl_->net.empty()) throw FormatError(network_file, "OpenCV loaded an empty network");
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

SegmentationNetwork SegmentationNetwork::Load(const fs::path& description, const fs::path& model_dir) {
  ModelDescription model = ReadModelDescription(description);
  const fs::path file = FindNetworkFile(model, description, model_dir);
  return SegmentationNetwork(std::move(model), file);
}

SegmentationNetwork::~SegmentationNetwork() = default;
SegmentationNetwork::SegmentationNetwork(SegmentationNetwork&&) noexcept = default;
SegmentationNetwork& SegmentationNetwork::operator=(SegmentationNetwork&&) noexcept = default;

const ModelDescription& SegmentationNetwork::model() const { return impl_->model; }
const fs::path& SegmentationNetwork::network_file() const { return impl_->network_file; }

FloatImage SegmentationNetwork::Run(int width, int height, std::span<const std::uint8_t> rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<size_t>(width) * height * 3)
    throw ValueError(fmt::format("segmentation: {} bytes is not a {}x{} RGB image", rgb.size(),
                                 width, height));
  cv::Mat view(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  return impl_->RunBgr(bgr);
}

FloatImage SegmentationNetwork::Run(const fs::path& image_path) {
  cv::Mat bgr;
  try {
    bgr = cv::imread(image_path.string(), cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw IoError(image_path, fmt::format("cannot read the image: {}", e.what()));
  }
  if (bgr.empty()) throw IoError(image_path, "cannot read the image (missing or not an image)");
  return impl_->RunBgr(bgr);
}

}  // namespace semrec
