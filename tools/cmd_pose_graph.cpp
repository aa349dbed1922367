// emvlio pose-graph INPUT.g2o --out OUTPUT.g2o [--json REPORT] [--reject-chi2 X]
// [--max-iterations N]: optimizes a 3D pose graph in g2o's format with the loop closure's own
// solver (backend::PoseGraph): the first vertex (or the file's FIX) is held, edges between
// vertices whose ids are not consecutive are loops, checked for consistency and rejected when
// they contradict the rest. Writes the optimized vertices with the accepted edges; exits 1 on
// unreadable input.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "estimator/backend/pose_graph.hpp"
#include "estimator/io/atomic_file.hpp"
#include "estimator/io/g2o_io.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {
namespace {

struct Built {
  backend::PoseGraph graph;
  std::vector<int> node_of_vertex;  // file vertex index -> graph node
  std::vector<int> edge_of;         // file edge index -> graph edge
};

// Node 0 is the held vertex: the file's first FIX, else its first vertex.
Built build(const io::G2oGraph& g, const backend::PoseGraphParams& params) {
  Built b{backend::PoseGraph(params), {}, {}};
  std::size_t held = 0;
  if (!g.fixed.empty())
    for (std::size_t i = 0; i < g.vertices.size(); ++i)
      if (g.vertices[i].id == g.fixed.front()) held = i;
  std::map<std::int64_t, int> node_of_id;
  b.node_of_vertex.assign(g.vertices.size(), -1);
  std::vector<std::size_t> order{held};
  for (std::size_t i = 0; i < g.vertices.size(); ++i)
    if (i != held) order.push_back(i);
  for (const std::size_t i : order) {
    b.node_of_vertex[i] = b.graph.add_node(g.vertices[i].T.isometry());
    node_of_id[g.vertices[i].id] = b.node_of_vertex[i];
  }
  for (const auto& e : g.edges) {
    const int from = node_of_id.at(e.from), to = node_of_id.at(e.to);
    const common::Matrix6d info = io::g2o_information_to_tangent(e.information);
    const bool loop = e.to - e.from != 1 && e.from - e.to != 1;
    const Eigen::Isometry3d T = e.T.isometry();
    b.edge_of.push_back(loop ? b.graph.add_loop(from, to, T, info) : b.graph.add_odometry(from, to, T, info));
  }
  return b;
}

nlohmann::json report_json(const io::G2oGraph& g, const Built& b, const backend::PoseGraphResult& r) {
  nlohmann::json loops = nlohmann::json::array();
  for (const auto& l : r.loops) {
    const auto it = std::find(b.edge_of.begin(), b.edge_of.end(), l.edge);
    const auto& e = g.edges[static_cast<std::size_t>(it - b.edge_of.begin())];
    loops.push_back({{"from", e.from}, {"to", e.to}, {"accepted", l.accepted}, {"chi2", l.chi2}});
  }
  const auto accepted = std::count_if(r.loops.begin(), r.loops.end(), [](const auto& l) { return l.accepted; });
  return {{"vertices", g.vertices.size()}, {"edges", g.edges.size()},
          {"loops", r.loops.size()}, {"loops_accepted", accepted},
          {"converged", r.converged}, {"solves", r.solves}, {"iterations", r.iterations},
          {"initial_cost", r.initial_cost}, {"final_cost", r.final_cost}, {"solve_ms", r.solve_ms},
          {"loop_verdicts", loops}};
}

// The input with the optimized vertex poses and without the rejected loops.
io::G2oGraph optimized(const io::G2oGraph& g, const Built& b, const backend::PoseGraphResult& r) {
  io::G2oGraph out = g;
  for (std::size_t i = 0; i < out.vertices.size(); ++i) out.vertices[i].T = io::G2oPose::of(b.graph.pose(b.node_of_vertex[i]));
  out.edges.clear();
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const bool rejected = std::any_of(r.loops.begin(), r.loops.end(),
                                      [&](const auto& l) { return l.edge == b.edge_of[i] && !l.accepted; });
    if (!rejected) out.edges.push_back(g.edges[i]);
  }
  return out;
}

}  // namespace

int run_pose_graph(const Args& args) {
  std::string out, json;
  backend::PoseGraphParams params;
  double gravity_sigma_deg = 0.0;
  ArgParser p("pose-graph INPUT.g2o",
              "Optimizes a 3D pose graph in g2o's format (VERTEX_SE3:QUAT, EDGE_SE3:QUAT, FIX)\n"
              "with the loop closure's solver: the first vertex (or FIX) is held; edges between\n"
              "non-consecutive ids are loops, and a loop that contradicts the rest (chi2 above\n"
              "--reject-chi2 after the solve) is rejected and the graph solved again without it.");
  p.option("--out", out, "the optimized graph (g2o): vertices moved, rejected loops left out", "FILE")
      .option("--json", json, "also write a report: loops accepted / rejected with their chi2, cost, time", "FILE")
      .option("--reject-chi2", params.loop_rejection_chi2, "reject a loop above this whitened squared residual (22.46)")
      .option("--max-iterations", params.max_iterations, "Levenberg-Marquardt iterations per solve (100)")
      .option("--gravity-sigma-deg", gravity_sigma_deg,
              "hold every vertex's roll and pitch to its input pose's within this sigma (0: off)");
  if (args.empty() || args[0].rfind("--", 0) == 0) {
    if (!p.parse(args)) return 0;
    throw UsageError("the INPUT.g2o file is required");
  }
  if (!p.parse(Args(args.begin() + 1, args.end()))) return 0;
  if (out.empty()) throw UsageError("--out is required");
  if (!(params.loop_rejection_chi2 >= 0.0)) throw UsageError("--reject-chi2 must be >= 0");
  if (params.max_iterations < 1) throw UsageError("--max-iterations must be >= 1");
  const io::G2oGraph g = io::read_g2o(args[0]);
  if (g.vertices.empty()) throw std::runtime_error(args[0] + ": no VERTEX_SE3:QUAT");
  if (!(gravity_sigma_deg >= 0.0)) throw UsageError("--gravity-sigma-deg must be >= 0");
  Built b = build(g, params);
  if (gravity_sigma_deg > 0.0)
    for (std::size_t i = 0; i < g.vertices.size(); ++i)
      b.graph.add_gravity_prior(b.node_of_vertex[i], b.graph.pose(b.node_of_vertex[i]), gravity_sigma_deg * M_PI / 180.0);
  const backend::PoseGraphResult r = b.graph.optimize();
  const nlohmann::json report = report_json(g, b, r);
  io::write_g2o(out, optimized(g, b, r));
  if (!json.empty()) io::write_file_atomically(json, report.dump(2) + "\n");
  std::printf("pose-graph: %zu vertices, %zu edges, %d loops (%d accepted); %d solves, %d iterations, cost %.6g -> %.6g, %.1f ms%s\n",
              g.vertices.size(), g.edges.size(), static_cast<int>(r.loops.size()), report["loops_accepted"].get<int>(),
              r.solves, r.iterations, r.initial_cost, r.final_cost, r.solve_ms, r.converged ? "" : " (not converged)");
  for (const auto& l : report["loop_verdicts"])
    if (!l["accepted"].get<bool>())
      std::printf("pose-graph: loop %lld -> %lld rejected (chi2 %.4g)\n", l["from"].get<long long>(), l["to"].get<long long>(),
                  l["chi2"].get<double>());
  return 0;
}

}  // namespace emvlio::tools
