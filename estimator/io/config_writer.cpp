#include "estimator/io/config.hpp"

#include <charconv>
#include <cstdio>
#include <cstdlib>

#include <yaml-cpp/yaml.h>

// The effective-config writer: the inverse of YamlReader, so a written config loads back unchanged.
namespace emvlio::io {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Shortest text that reads back as the same double.
std::string format_double(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string out(buf, res.ptr);
  if (out.find_first_of(".eEn") == std::string::npos) out += ".0";  // keep it a float in YAML
  return out;
}

YAML::Node flow_sequence() {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace


struct YamlWriter::Impl {
  YAML::Node node{YAML::NodeType::Map};
};

YamlWriter::YamlWriter() : impl_(std::make_unique<Impl>()) {}
YamlWriter::YamlWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
YamlWriter::~YamlWriter() = default;

void YamlWriter::field(std::string_view key, double v) {
  impl_->node[std::string(key)] = format_double(v);
}
void YamlWriter::field(std::string_view key, float v) { field(key, static_cast<double>(v)); }
void YamlWriter::field(std::string_view key, int v) { impl_->node[std::string(key)] = v; }
void YamlWriter::field(std::string_view key, std::int64_t v) { impl_->node[std::string(key)] = v; }
void YamlWriter::field(std::string_view key, bool v) { impl_->node[std::string(key)] = v; }
void YamlWriter::field(std::string_view key, const std::string& v) {
  impl_->node[std::string(key)] = v;
}

void YamlWriter::field(std::string_view key, const std::vector<double>& v) {
  YAML::Node seq = flow_sequence();
  for (double x : v) seq.push_back(format_double(x));
  impl_->node[std::string(key)] = seq;
}

void YamlWriter::field(std::string_view key, const std::vector<std::string>& v) {
  YAML::Node seq = flow_sequence();
  for (const auto& x : v) seq.push_back(x);
  impl_->node[std::string(key)] = seq;
}

void YamlWriter::field(std::string_view key, const Eigen::Vector3d& v) {
  field(key, std::vector<double>(v.data(), v.data() + 3));
}
void YamlWriter::field(std::string_view key, const Eigen::Vector4d& v) {
  field(key, std::vector<double>(v.data(), v.data() + 4));
}

void YamlWriter::field(std::string_view key, const Eigen::Isometry3d& v) {
  YAML::Node rows(YAML::NodeType::Sequence);
  const Eigen::Matrix4d M = v.matrix();
  for (int r = 0; r < 4; ++r) {
    YAML::Node row = flow_sequence();
    for (int c = 0; c < 4; ++c) row.push_back(format_double(M(r, c)));
    rows.push_back(row);
  }
  impl_->node[std::string(key)] = rows;
}

// Degrees rounded to 15 significant digits: a file's "-30.67" reads as radians and writes back
// as -30.67, not as the last-bit neighbour the two conversions leave (which would then drift
// on every round trip); 1e-15 of a degree is far below any angle a rig knows.
static double rounded_degrees(double rad) {
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", rad * 180.0 / kPi);
  return std::strtod(text, nullptr);
}

void YamlWriter::write_degrees(std::string_view key, double rad) { field(key, rounded_degrees(rad)); }
void YamlWriter::write_degrees(std::string_view key, const std::vector<double>& rad) {
  std::vector<double> deg;
  for (double r : rad) deg.push_back(rounded_degrees(r));
  field(key, deg);
}

void YamlWriter::attach(std::string_view key, const YamlWriter& child) {
  impl_->node[std::string(key)] = child.impl_->node;
}
void YamlWriter::begin_list(std::string_view key) {
  impl_->node[std::string(key)] = YAML::Node(YAML::NodeType::Sequence);
}
void YamlWriter::append(std::string_view key, const YamlWriter& child) {
  impl_->node[std::string(key)].push_back(child.impl_->node);
}

std::string YamlWriter::str() const {
  YAML::Emitter out;
  out << impl_->node;
  return std::string(out.c_str()) + "\n";
}

}  // namespace emvlio::io
