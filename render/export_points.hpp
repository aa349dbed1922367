#pragma once
// What every export format writes: the map points (display budget and colours exactly as in
// the snapshots) and the trajectories as polylines with their colours. No assimp, no PCL.
#include <vector>

#include <Eigen/Core>

#include "render/scene.hpp"
#include "render/snapshot_geometry.hpp"

namespace emvlio::render {

struct ExportLine {
  std::vector<Eigen::Vector3d> points;
  Rgba color;
  const char* name;
};

struct ExportContent {
  std::vector<PointVertex> points;  // world coordinates (origin 0), coloured
  std::vector<ExportLine> lines;    // trajectory, ground truth (non-empty ones only)
};

ExportContent export_content(const Scene& scene, const RenderParams& params);

// The PCD part of export_scene (pcd_export.cpp: our own header, packed x y z rgb).
std::vector<std::uint8_t> export_pcd(const ExportContent& content);

}  // namespace emvlio::render
