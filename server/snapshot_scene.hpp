#pragma once
// The one place that knows both an OdometrySnapshot and a render::Scene: the adapter, the
// server's render function (built on the render thread, which then owns the OSMesa context)
// and the mesh exports of a completed job.
#include <string>

#include "estimator/odometry/odometry_snapshot.hpp"
#include "render/scene.hpp"
#include "server/render_worker.hpp"

namespace emvlio::server {

// Map points as they are; the trajectory as a polyline of IMU positions; the newest pose as
// the marker; keyframes as camera frusta looking along the body's x axis.
render::Scene scene_from_snapshot(const odometry::OdometrySnapshot& snapshot);

render::View view_for(const RenderRequest& request);

// OffscreenContext + SnapshotRenderer created on the calling (render) thread; PNG encoded
// deterministically (render::encode_png).
RenderFactory make_snapshot_render_factory(const render::RenderParams& params);

// map.glb, map.ply (binary), map.obj (+ map.mtl)
// from the final snapshot, each written atomically into dir.
void write_mesh_exports(const odometry::OdometrySnapshot& snapshot, const std::string& dir,
                        const render::RenderParams& params);

}  // namespace emvlio::server
