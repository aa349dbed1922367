#include "estimator/io/camera_image_file.hpp"

#include <stdexcept>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/image_codec.hpp"

namespace emvlio::io {

common::CameraImage read_camera_image_file(const std::string& file, const common::CameraParams& cam,
                                           common::Timestamp stamp) {
  const std::string bytes = read_file(file);
  GreyImage g;
  try {
    g = decode_grey(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
  try {
    return camera_image_from(std::move(g), cam, stamp);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
}

common::CameraImage camera_image_from(GreyImage&& g, const common::CameraParams& cam, common::Timestamp stamp) {
  if (g.width != cam.width || g.height != cam.height)
    throw std::runtime_error("image is " + std::to_string(g.width) + "x" + std::to_string(g.height) +
                             ", the rig says camera " + cam.id + " is " + std::to_string(cam.width) + "x" +
                             std::to_string(cam.height));
  common::CameraImage img;
  img.camera_id = cam.id;
  img.stamp = stamp;
  img.width = g.width;
  img.height = g.height;
  img.pixels = std::move(g.pixels);
  return img;
}

}  // namespace emvlio::io
