#pragma once
// One camera image stored as a file (PNG or JPEG), as the sequence-folder and ASL readers hold
// them: decoded to grey and checked against the rig's resolution for that camera.
#include <string>

#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/io/image_codec.hpp"

namespace emvlio::io {

// Decoded pixels as the camera's image; throws std::runtime_error ("image is WxH, the rig says
// camera C is ...") when the size is not the camera's.
common::CameraImage camera_image_from(GreyImage&& grey, const common::CameraParams& camera, common::Timestamp stamp);

// Throws std::runtime_error naming the file when it cannot be read or decoded, or when its
// size is not the camera's.
common::CameraImage read_camera_image_file(const std::string& file, const common::CameraParams& camera,
                                           common::Timestamp stamp);

}  // namespace emvlio::io
