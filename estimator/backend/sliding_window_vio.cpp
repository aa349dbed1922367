#include "estimator/backend/sliding_window_vio.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <ceres/ceres.h>

#include "estimator/backend/factors.hpp"
#include "estimator/backend/marginalization.hpp"
#include "estimator/backend/reprojection_factor.hpp"
#include "estimator/backend/vio_costs.hpp"
#include "estimator/backend/vio_features.hpp"
#include "estimator/backend/window_state.hpp"

namespace emvlio::backend {

namespace {

struct Node : StateBlocks {
  std::int64_t serial = 0;
  bool keyframe = false;
  bool stationary = false;        // a zero-velocity factor holds sb's velocity
  // A zero-motion factor holds the pose to the previous node's, in place of the IMU factor
  // (at rest a vibrating IMU's integration drifts; its biases follow their random walk).
  bool held = false;
  std::optional<ImuFactor> edge;  // from the previous state; none on the first
};

}  // namespace

struct SlidingWindowVio::Impl {
  VioParams params;
  common::ImuParams imu;
  Eigen::Vector3d g;
  std::vector<VioCamera> cameras;
  std::deque<std::unique_ptr<Node>> nodes;
  FeatureBook book;
  LinearPrior prior;
  common::NavState newest;
  std::int64_t next_serial = 0;
  PoseManifold manifold;
  bool still_since_keyframe = false;  // the newest keyframe and every frame set since were stationary

  Node* node_by_serial(std::int64_t serial) const {
    for (const auto& n : nodes)
      if (n->serial == serial) return n.get();
    return nullptr;
  }
  Node& last_keyframe() const {
    for (auto it = nodes.rbegin(); it != nodes.rend(); ++it)
      if ((*it)->keyframe) return **it;
    return *nodes.front();
  }
  Eigen::Isometry3d T_world_cam(const Node& n, std::uint32_t camera) const {
    return n.T_world_imu() * cameras[camera].T_imu_cam;
  }
  double scale(std::uint32_t camera) const { return cameras[camera].focal_px / params.pixel_sigma; }
  bool usable(const FeatureTrack& t) const {
    return t.estimated && static_cast<int>(t.observations.size()) >= params.min_observations;
  }

  Node& push_node(const common::NavState& state, bool keyframe);
  void add_observations(const Node& node, const VioFrame& frame);
  KeyframeDecision decide(const VioFrame& frame, const Node& now) const;
  void initialize_depths();
  std::unique_ptr<ReprojectionFactor> reprojection(const FeatureTrack& t, const TrackObservation& o) const;
  void add_visual_terms(FeatureTrack& t, ceres::Problem& problem, ceres::LossFunction* loss);
  void solve(VioResult& result);
  int remove_outliers();
  std::string failure_reason(const Node& n, const common::NavState& predicted, int used, int observed) const;
  void drop_newest();
  void marginalize_oldest();
  void reanchor_oldest_tracks(const Node& oldest);
  std::vector<BlockSpec> node_blocks(const std::vector<double*>& touched) const;

  // What links node n to the node before it: the IMU factor, or for a held node the zero
  // motion and the biases' random walk. Each with the blocks it reads.
  std::vector<std::pair<ceres::CostFunction*, std::vector<double*>>> motion_terms(Node& prev, Node& n) const {
    if (!n.held) return {{imu_cost(*n.edge), {prev.pose, prev.sb, n.pose, n.sb}}};
    return {{zero_motion_cost(params.zupt), {prev.pose, n.pose}},
            {bias_continuity_cost(imu, n.edge->dt), {prev.sb, n.sb}}};
  }
};

Node& SlidingWindowVio::Impl::push_node(const common::NavState& state, bool keyframe) {
  auto n = std::make_unique<Node>();
  n->serial = next_serial++;
  n->keyframe = keyframe;
  store(state, *n);
  nodes.push_back(std::move(n));
  return *nodes.back();
}

void SlidingWindowVio::Impl::add_observations(const Node& node, const VioFrame& frame) {
  for (const auto& o : frame.observations) {
    if (o.camera >= cameras.size() || !o.bearing.allFinite() || o.bearing.norm() < 0.5) continue;
    book.add(o.feature_id, o.camera, {node.serial, o.bearing.normalized(), o.depth_m > 0 ? o.depth_m : 0.0});
  }
}

// VINS-Mono's keyframe rule over every camera at once (keyframe_policy.hpp), against the
// newest keyframe, with the IMU's rotation since then taken out.
KeyframeDecision SlidingWindowVio::Impl::decide(const VioFrame& frame, const Node& now) const {
  const Node& kf = last_keyframe();
  std::vector<CameraParallaxInput> in(cameras.size());
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    in[c].focal_px = cameras[c].focal_px;
    const Eigen::Matrix3d R_ic = cameras[c].T_imu_cam.linear();
    in[c].R_now_then = (now.T_world_imu().linear() * R_ic).transpose() * (kf.T_world_imu().linear() * R_ic);
  }
  for (const auto& o : frame.observations) {
    const auto it = book.tracks().find(o.feature_id);
    if (o.camera >= cameras.size() || it == book.tracks().end()) continue;
    const TrackObservation* then = it->second.at(kf.serial);
    if (!then) continue;
    in[o.camera].bearings_then.push_back(then->bearing);
    in[o.camera].bearings_now.push_back(o.bearing.normalized());
  }
  return decide_keyframe(in, common::to_seconds(now.stamp - kf.stamp), params.keyframe);
}

// A new track's inverse depth: from the LiDAR where the anchor has a depth, else triangulated
// from the window's poses, else init_depth_m (to be refined by the solve, as VINS-Mono does).
void SlidingWindowVio::Impl::initialize_depths() {
  const double min_angle = params.min_triangulation_angle_deg * M_PI / 180.0;
  for (auto& [id, t] : book.tracks()) {
    if (t.estimated || static_cast<int>(t.observations.size()) < params.min_observations) continue;
    const Node* anchor = node_by_serial(t.anchor().node);
    if (t.anchor().depth_m > 0) {
      t.inverse_depth = 1.0 / t.anchor().depth_m;
    } else {
      std::vector<Eigen::Vector3d> centres, dirs;
      for (const auto& o : t.observations) {
        const Eigen::Isometry3d T = T_world_cam(*node_by_serial(o.node), t.camera);
        centres.push_back(T.translation());
        dirs.push_back(T.linear() * o.bearing);
      }
      const auto X = triangulate_midpoint(centres, dirs, min_angle);
      const auto lambda = X ? inverse_depth_of(*X, T_world_cam(*anchor, t.camera), t.anchor().bearing,
                                               params.min_depth_m, params.max_depth_m)
                            : std::nullopt;
      t.inverse_depth = lambda ? *lambda : 1.0 / params.init_depth_m;
      t.depth_guessed = !lambda;
    }
    t.estimated = true;
  }
}

std::unique_ptr<ReprojectionFactor> SlidingWindowVio::Impl::reprojection(const FeatureTrack& t,
                                                                          const TrackObservation& o) const {
  return std::make_unique<ReprojectionFactor>(t.anchor().bearing, o.bearing, cameras[t.camera].T_imu_cam,
                                              scale(t.camera));
}

void SlidingWindowVio::Impl::add_visual_terms(FeatureTrack& t, ceres::Problem& problem, ceres::LossFunction* loss) {
  double* lambda = &t.inverse_depth;
  Node* anchor = node_by_serial(t.anchor().node);
  for (std::size_t k = 1; k < t.observations.size(); ++k) {
    Node* j = node_by_serial(t.observations[k].node);
    problem.AddResidualBlock(reprojection(t, t.observations[k]).release(), loss, anchor->pose, j->pose, lambda);
  }
  if (t.anchor().depth_m > 0)
    problem.AddResidualBlock(
        new InverseDepthPrior(t.anchor().depth_m, params.lidar_depth_relative_sigma * t.anchor().depth_m), nullptr,
        lambda);
  else if (t.depth_guessed && params.guessed_inverse_depth_sigma > 0)
    problem.AddResidualBlock(guessed_depth_cost(params.init_depth_m, params.guessed_inverse_depth_sigma), nullptr, lambda);
}

void SlidingWindowVio::Impl::solve(VioResult& result) {
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    Node& n = *nodes[k];
    problem.AddParameterBlock(n.pose, 7, &manifold);
    problem.AddParameterBlock(n.sb, 9);
    if (k > 0)
      for (auto& [cost, blocks] : motion_terms(*nodes[k - 1], n)) problem.AddResidualBlock(cost, nullptr, blocks);
    if (n.stationary) problem.AddResidualBlock(zero_velocity_cost(params.zupt.velocity_sigma_mps), nullptr, n.sb);
  }
  problem.AddResidualBlock(new LinearPriorCost(prior), nullptr, prior.parameter_blocks());
  ceres::LossFunction* loss = new ceres::HuberLoss(params.huber_sigmas);  // shared: Ceres deletes it once
  result.features_used_per_camera.assign(cameras.size(), 0);
  for (auto& [id, t] : book.tracks()) {
    if (!usable(t)) continue;
    add_visual_terms(t, problem, loss);
    ++result.features_used;
    ++result.features_used_per_camera[t.camera];
  }
  if (result.features_used == 0) delete loss;
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.max_num_iterations = params.max_iterations;
  if (params.max_solver_time_s > 0) options.max_solver_time_in_seconds = params.max_solver_time_s;
  options.num_threads = 1;  // deterministic
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  result.iterations = static_cast<int>(summary.iterations.size());
}

// Drops tracks that the solve put behind a camera, outside the depth bounds, or whose mean
// reprojection error stays above outlier_px (VINS-Mono: 3 px).
int SlidingWindowVio::Impl::remove_outliers() {
  std::vector<std::uint64_t> bad;
  for (const auto& [id, t] : book.tracks()) {
    if (!usable(t)) continue;
    const double depth = 1.0 / t.inverse_depth;
    bool ok = t.inverse_depth > 0 && depth >= params.min_depth_m && depth <= params.max_depth_m;
    double sum_px = 0.0;
    const Node* anchor = node_by_serial(t.anchor().node);
    for (std::size_t k = 1; ok && k < t.observations.size(); ++k) {
      const ReprojectionFactor f(t.anchor().bearing, t.observations[k].bearing, cameras[t.camera].T_imu_cam,
                                 scale(t.camera));  // on the stack: this runs per observation
      Eigen::Vector2d r;
      ok = f.evaluate(anchor->pose, node_by_serial(t.observations[k].node)->pose, t.inverse_depth, r, nullptr);
      sum_px += r.norm() * params.pixel_sigma;
    }
    if (!ok || sum_px / static_cast<double>(t.observations.size() - 1) > params.outlier_px) bad.push_back(id);
  }
  for (std::uint64_t id : bad) book.erase(id);
  return static_cast<int>(bad.size());
}

// `used`: features in the solve; `observed`: features in the newest frame set. A window not
// yet full has few features in its solve by nature, but a frame set that sees next to nothing
// (every camera blind) leaves the state to the IMU alone: that is a failure at once.
std::string SlidingWindowVio::Impl::failure_reason(const Node& n, const common::NavState& predicted, int used,
                                                   int observed) const {
  const common::NavState s = load(n);
  const std::string diverged = divergence_reason(s, params.bounds);
  std::ostringstream why;
  if (!diverged.empty())
    why << diverged;
  else if ((s.p_world_imu - predicted.p_world_imu).norm() > params.max_correction_m)
    why << "correction " << (s.p_world_imu - predicted.p_world_imu).norm() << " m > " << params.max_correction_m;
  else if (static_cast<int>(nodes.size()) > params.window_size && used < params.min_features)
    why << "features " << used << " < " << params.min_features;
  else if (observed < params.min_features)
    why << "features " << observed << " seen < " << params.min_features;
  return why.str();
}

// The newest state was not a keyframe: the next frame set takes its place. Its IMU interval is
// re-integrated by the caller from the last keyframe, its visual measurements are dropped.
void SlidingWindowVio::Impl::drop_newest() {
  book.remove_node(nodes.back()->serial);
  nodes.pop_back();
}

// Tracks anchored at the oldest state move their anchor to their next observation, keeping
// their point (its inverse depth re-expressed there); tracks seen nowhere else go.
void SlidingWindowVio::Impl::reanchor_oldest_tracks(const Node& oldest) {
  for (auto& [id, t] : book.tracks()) {
    if (t.anchor().node != oldest.serial || t.observations.size() < 2 || !t.estimated) continue;
    const Eigen::Vector3d X = T_world_cam(oldest, t.camera) * (t.anchor().bearing / t.inverse_depth);
    const TrackObservation& next = t.observations[1];
    const auto lambda = inverse_depth_of(X, T_world_cam(*node_by_serial(next.node), t.camera), next.bearing,
                                         params.min_depth_m, params.max_depth_m);
    t.estimated = next.depth_m > 0 || lambda.has_value();  // else initialized again later
    if (t.estimated) t.inverse_depth = next.depth_m > 0 ? 1.0 / next.depth_m : *lambda;
  }
  book.remove_node(oldest.serial);
}

// The blocks of the window states among `touched`, in window order.
std::vector<BlockSpec> SlidingWindowVio::Impl::node_blocks(const std::vector<double*>& touched) const {
  auto has = [&](const double* p) { return std::find(touched.begin(), touched.end(), p) != touched.end(); };
  std::vector<BlockSpec> out;
  for (const auto& n : nodes)
    for (const BlockSpec& b : n->blocks())
      if (has(b.block)) out.push_back(b);
  return out;
}

// The Schur complement of the oldest keyframe's state and of the inverse depths anchored in it
// out of every factor touching them (the prior, the IMU factor to the next state, those
// features' reprojection factors and LiDAR depth priors), into the new linear prior.
void SlidingWindowVio::Impl::marginalize_oldest() {
  Node& x0 = *nodes[0];
  Node& x1 = *nodes[1];
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  ceres::HuberLoss huber(params.huber_sigmas);
  std::vector<MarginalizationTerm> terms;
  std::vector<double*> touched;
  auto add = [&](ceres::CostFunction* c, const ceres::LossFunction* loss, std::vector<double*> blocks) {
    costs.emplace_back(c);
    touched.insert(touched.end(), blocks.begin(), blocks.end());
    terms.push_back({c, loss, std::move(blocks)});
  };
  add(new LinearPriorCost(prior), nullptr, prior.parameter_blocks());
  for (auto& [cost, blocks] : motion_terms(x0, x1)) add(cost, nullptr, blocks);
  if (x0.stationary) add(zero_velocity_cost(params.zupt.velocity_sigma_mps), nullptr, {x0.sb});
  std::vector<BlockSpec> marginalized = x0.blocks();
  for (auto& [id, t] : book.tracks()) {
    if (!usable(t) || t.anchor().node != x0.serial) continue;
    for (std::size_t k = 1; k < t.observations.size(); ++k)
      add(reprojection(t, t.observations[k]).release(), &huber,
          {x0.pose, node_by_serial(t.observations[k].node)->pose, &t.inverse_depth});
    if (t.anchor().depth_m > 0)
      add(new InverseDepthPrior(t.anchor().depth_m, params.lidar_depth_relative_sigma * t.anchor().depth_m), nullptr,
          {&t.inverse_depth});
    marginalized.push_back({&t.inverse_depth, BlockKind::kVector, 1});
  }
  std::vector<double*> kept_candidates;
  for (double* p : touched)
    if (p != x0.pose && p != x0.sb) kept_candidates.push_back(p);
  prior = marginalize(terms, marginalized, node_blocks(kept_candidates));
  reanchor_oldest_tracks(x0);
  nodes.pop_front();
  nodes.front()->edge.reset();
}

SlidingWindowVio::SlidingWindowVio(const VioParams& params, const common::ImuParams& imu,
                                   std::vector<VioCamera> cameras)
    : impl_(std::make_unique<Impl>()) {
  for (const auto& c : cameras)
    if (!(c.focal_px > 0.0)) throw std::invalid_argument("SlidingWindowVio: a camera's focal length must be > 0");
  impl_->params = params;
  impl_->imu = imu;
  impl_->g = Eigen::Vector3d(0.0, 0.0, -imu.gravity_mps2);
  impl_->cameras = std::move(cameras);
}

SlidingWindowVio::~SlidingWindowVio() = default;

void SlidingWindowVio::initialize(const common::NavState& state, const VioFrame& frame) {
  reset();
  Impl& m = *impl_;
  Node& n = m.push_node(state, true);
  n.stationary = frame.stationary;
  m.still_since_keyframe = frame.stationary;
  m.add_observations(n, frame);
  m.prior = diagonal_prior(n.blocks(), m.params.init.inverse_sigmas());
  m.newest = load(n);
}

VioResult SlidingWindowVio::initialize_window(const std::vector<common::NavState>& states,
                                             const std::vector<VioFrame>& frames,
                                             const std::vector<imu::Preintegration>& pre) {
  Impl& m = *impl_;
  if (states.empty() || frames.size() != states.size() || pre.size() + 1 != states.size() ||
      static_cast<int>(states.size()) > m.params.window_size + 1)
    throw std::invalid_argument("SlidingWindowVio::initialize_window: states, frames and IMU intervals do not fit");
  initialize(states[0], frames[0]);
  for (std::size_t k = 1; k < states.size(); ++k) {
    Node& n = m.push_node(states[k], true);
    n.edge.emplace(pre[k - 1], m.g);
    m.add_observations(n, frames[k]);
  }
  m.still_since_keyframe = false;
  m.initialize_depths();
  VioResult r;
  r.keyframe = true;
  r.keyframe_reason = "window start";
  m.solve(r);
  r.outliers_removed = m.remove_outliers();
  m.newest = load(*m.nodes.back());
  r.state = m.newest;
  r.reason = divergence_reason(r.state, m.params.bounds);
  r.failed = !r.reason.empty();
  return r;
}

bool SlidingWindowVio::initialized() const { return !impl_->nodes.empty(); }

void SlidingWindowVio::reset() {
  impl_->nodes.clear();
  impl_->book.clear();
  impl_->prior = LinearPrior{};
  impl_->still_since_keyframe = false;
}

VioResult SlidingWindowVio::add_frame(const VioFrame& frame, const imu::Preintegration& pre) {
  if (!initialized()) throw std::logic_error("SlidingWindowVio::add_frame before initialize");
  Impl& m = *impl_;
  if (!m.nodes.back()->keyframe) m.drop_newest();
  const Node& kf = *m.nodes.back();
  common::NavState predicted = pre.predict(load(kf), load(kf).bias, m.g);
  predicted.stamp = frame.stamp;
  Node& now = m.push_node(predicted, false);
  now.stationary = frame.stationary;
  now.edge.emplace(pre, m.g);
  const KeyframeDecision decision = m.decide(frame, now);
  now.keyframe = decision.keyframe;
  now.held = frame.stationary && m.still_since_keyframe;  // nodes[size - 2] is the newest keyframe
  m.still_since_keyframe = now.keyframe ? frame.stationary : m.still_since_keyframe && frame.stationary;
  m.add_observations(now, frame);
  m.initialize_depths();
  VioResult r;
  r.keyframe = decision.keyframe;
  r.keyframe_reason = decision.reason;
  m.solve(r);
  r.outliers_removed = m.remove_outliers();
  m.newest = load(now);
  r.state = m.newest;
  r.reason = m.failure_reason(now, predicted, r.features_used, static_cast<int>(frame.observations.size()));
  r.failed = !r.reason.empty();
  if (!r.failed && now.keyframe && static_cast<int>(m.nodes.size()) > m.params.window_size) {
    m.marginalize_oldest();
    r.marginalized = true;
  }
  return r;
}

common::Timestamp SlidingWindowVio::last_keyframe_stamp() const { return impl_->last_keyframe().stamp; }
common::ImuBias SlidingWindowVio::last_keyframe_bias() const { return load(impl_->last_keyframe()).bias; }
const common::NavState& SlidingWindowVio::newest() const { return impl_->newest; }
int SlidingWindowVio::size() const { return static_cast<int>(impl_->nodes.size()); }

}  // namespace emvlio::backend
