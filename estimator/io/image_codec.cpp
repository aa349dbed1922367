#include "estimator/io/image_codec.hpp"

#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace emvlio::io {

namespace {

GreyImage from_mat(const cv::Mat& grey) {
  GreyImage out;
  out.width = grey.cols;
  out.height = grey.rows;
  out.pixels.resize(static_cast<std::size_t>(grey.cols) * grey.rows);
  for (int r = 0; r < grey.rows; ++r)
    std::copy(grey.ptr<std::uint8_t>(r), grey.ptr<std::uint8_t>(r) + grey.cols,
              out.pixels.begin() + static_cast<std::ptrdiff_t>(r) * grey.cols);
  return out;
}

struct RawFormat {
  int channels;
  int bytes_per_channel;
  int to_grey;  // cv::COLOR_* code, or -1 when already grey
};

RawFormat raw_format(const std::string& e) {
  if (e == "mono8" || e == "8UC1") return {1, 1, -1};
  if (e == "mono16" || e == "16UC1") return {1, 2, -1};
  if (e == "bgr8") return {3, 1, cv::COLOR_BGR2GRAY};
  if (e == "rgb8") return {3, 1, cv::COLOR_RGB2GRAY};
  if (e == "bgra8") return {4, 1, cv::COLOR_BGRA2GRAY};
  if (e == "rgba8") return {4, 1, cv::COLOR_RGBA2GRAY};
  throw std::runtime_error("image encoding '" + e +
                           "' is not supported (mono8, mono16, bgr8, rgb8, bgra8, rgba8)");
}

}  // namespace

GreyImage decode_grey(const std::uint8_t* data, std::size_t size, std::uint64_t max_pixels) {
  if (size == 0) throw std::runtime_error("empty compressed image");
  ImageSize stated;
  try {
    stated = stated_image_size(data, size);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("compressed image does not decode: ") + e.what());
  }
  if (std::uint64_t{stated.width} * stated.height > max_pixels)
    throw std::runtime_error("compressed image states " + std::to_string(stated.width) + "x" +
                             std::to_string(stated.height) + " pixels, more than the cap of " +
                             std::to_string(max_pixels));
  const cv::Mat buf(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(data));
  cv::Mat img;
  try {
    img = cv::imdecode(buf, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(std::string("image does not decode: ") + e.what());
  }
  if (img.empty() || img.type() != CV_8UC1)
    throw std::runtime_error("compressed image does not decode (not a valid PNG or JPEG)");
  return from_mat(img);
}

std::vector<std::uint8_t> encode_png(const GreyImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height)
    throw std::runtime_error("encode_png: pixel count does not match width x height");
  const cv::Mat m(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  std::vector<std::uint8_t> out;
  // OpenCV's default PNG settings (no parameters): SUB filter, zlib level 1, run-length
  // strategy, the fastest lossless choice here. On the simulator's 720 x 540 frames: 7.4 ms
  // against 21.4 ms at level 3; passing IMWRITE_PNG_COMPRESSION at all turns libpng's adaptive
  // filters back on (level 1 with RLE: `emvlio sim` quad_medium 30 s to a folder took 33-37
  // CPU-s against 28-31 s, for 3 % smaller files). Deterministic.
  if (!cv::imencode(".png", m, out))
    throw std::runtime_error("encode_png: OpenCV failed to encode");
  return out;
}

GreyImage grey_from_raw(const std::string& encoding, int width, int height, std::size_t step,
                        bool big_endian, const std::uint8_t* data, std::size_t size) {
  const RawFormat f = raw_format(encoding);
  const std::size_t row = static_cast<std::size_t>(width) * f.channels * f.bytes_per_channel;
  if (width <= 0 || height <= 0) throw std::runtime_error("image of size 0");
  if (step < row)
    throw std::runtime_error("image step " + std::to_string(step) + " < width x pixel size " +
                             std::to_string(row));
  if (size < step * static_cast<std::size_t>(height - 1) + row)
    throw std::runtime_error("image data has " + std::to_string(size) + " bytes, " +
                             std::to_string(width) + "x" + std::to_string(height) + " " +
                             encoding + " needs " + std::to_string(step * height));
  GreyImage out;
  out.width = width;
  out.height = height;
  out.pixels.resize(static_cast<std::size_t>(width) * height);
  if (f.bytes_per_channel == 2) {  // mono16: keep the high byte
    const int hi = big_endian ? 0 : 1;
    for (int r = 0; r < height; ++r)
      for (int c = 0; c < width; ++c)
        out.pixels[static_cast<std::size_t>(r) * width + c] = data[r * step + 2 * c + hi];
    return out;
  }
  const cv::Mat src(height, width, CV_8UC(f.channels), const_cast<std::uint8_t*>(data), step);
  if (f.to_grey < 0) return from_mat(src);
  cv::Mat grey;
  cv::cvtColor(src, grey, f.to_grey);
  return from_mat(grey);
}

}  // namespace emvlio::io
