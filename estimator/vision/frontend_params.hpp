#pragma once
// The visual frontend's tuning, the vision.* section of estimator.yaml.
#include "estimator/common/params.hpp"
#include "estimator/vision/camera_health.hpp"
#include "estimator/vision/depth_association.hpp"
#include "estimator/vision/feature_tracker_params.hpp"

namespace emvlio::vision {

struct VisionParams {
  // Worker threads for the cameras of a frame set (2 cores on the target machine); the
  // results are the same for any number.
  int workers = 2;
  // Images of different cameras belong to one frame set when their stamps are within this
  // fraction of the frame period of each other (half a period: the nearest set).
  double frame_set_tolerance = 0.5;
  FeatureTrackerParams tracker;
  CameraHealthParams health;
  DepthAssociationParams depth;

  template <class V>
  void visit(V& v) {
    v.field("workers", workers, common::Limits<int>{1, 64});
    v.field("frame_set_tolerance", frame_set_tolerance, common::Limits<double>{0.0, 0.5});
    v.section("tracker", tracker);
    v.section("health", health);
    v.section("depth", depth);
  }
};

}  // namespace emvlio::vision
