#include "estimator/io/config.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "estimator/common/lie.hpp"

namespace emvlio::io {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string format_location(const std::string& file, const std::string& key, int line) {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ":" << line;
  s << ": " << key;
  if (line == 0) s << " (from --set)";
  return s.str();
}

// Config strings end up in file paths, topics, logs and JSON: valid UTF-8 without control
// characters. (yaml-cpp keeps invalid bytes as they are, and our writer would not write
// them back as they were: two camera ids that differ only there come back equal.)
const char* text_problem(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) return "must not contain control characters";
    int len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    if (len == 0 || i + static_cast<std::size_t>(len) > s.size()) return "is not valid UTF-8";
    std::uint32_t cp = len == 1 ? c : (c & (0x7f >> len));
    for (int k = 1; k < len; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if ((cc >> 6) != 0x2) return "is not valid UTF-8";
      cp = (cp << 6) | (cc & 0x3f);
    }
    const std::uint32_t min_cp[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min_cp[len] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return "is not valid UTF-8";
    i += static_cast<std::size_t>(len);
  }
  return nullptr;
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string key_path, int line,
                         const std::string& message)
    : std::runtime_error(format_location(file, key_path, line) + ": " + message),
      file_(std::move(file)),
      key_path_(std::move(key_path)),
      line_(line) {}

ConfigOverride parse_override(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw ConfigError("--set", std::string(text), 0, "expected key.path=value");
  return {std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

// ---------------------------------------------------------------------------------------------
// Reader

struct YamlReader::Impl {
  YAML::Node node;  // a mapping
  std::string file;
  std::string path;
  std::shared_ptr<const std::set<std::string>> overridden;
  std::set<std::string> consumed;

  std::string key_path(std::string_view key) const {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  }
  int line_of(const YAML::Node& n, const std::string& full_key) const {
    if (overridden->count(full_key)) return 0;
    const int line = n.Mark().line;
    return line >= 0 ? line + 1 : -1;
  }
  [[noreturn]] void fail(std::string_view key, const YAML::Node& n, const std::string& msg) const {
    const std::string full = key_path(key);
    throw ConfigError(file, full, line_of(n, full), msg);
  }
  // The value at key, or an undefined node when absent. Marks the key as known.
  YAML::Node get(std::string_view key) {
    consumed.insert(std::string(key));
    const YAML::Node& self = node;
    YAML::Node child = self[std::string(key)];
    if (child.IsDefined() && child.IsNull()) fail(key, child, "has no value");
    return child;
  }
  template <class T>
  T scalar(std::string_view key, const YAML::Node& n, const char* what) const {
    if (!n.IsScalar()) fail(key, n, std::string("expected ") + what);
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(key, n, std::string("expected ") + what + ", got '" + n.Scalar() + "'");
    }
  }
  std::string text(std::string_view key, const YAML::Node& n) const {
    std::string v = scalar<std::string>(key, n, "a string");
    if (const char* problem = text_problem(v)) fail(key, n, problem);
    return v;
  }
  template <class T, class L>
  void check(std::string_view key, const YAML::Node& n, T v, const common::Limits<L>& lim) const {
    if (!std::isfinite(static_cast<double>(v))) fail(key, n, "must be finite");
    if (!lim.contains(static_cast<L>(v))) {
      std::ostringstream s;
      s << "value " << v << " is outside [" << lim.min << ", " << lim.max << "]";
      fail(key, n, s.str());
    }
  }
  std::vector<double> numbers(std::string_view key, const YAML::Node& n,
                              const common::Limits<double>& lim) const {
    if (!n.IsSequence()) fail(key, n, "expected a list of numbers");
    std::vector<double> out;
    for (const auto& item : n) {
      const double v = scalar<double>(key, item, "a number");
      check(key, item, v, lim);
      out.push_back(v);
    }
    return out;
  }
};

YamlReader::YamlReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
YamlReader::~YamlReader() = default;

void YamlReader::field(std::string_view key, double& v, common::Limits<double> lim) {
  const YAML::Node n = impl_->get(key);
  if (!n.IsDefined()) return;
  const double x = impl_->scalar<double>(key, n, "a number");
  impl_->check(key, n, x, lim);
  v = x;
}

void YamlReader::field(std::string_view key, float& v, common::Limits<double> lim) {
  double d = v;
  field(key, d, lim);
  v = static_cast<float>(d);
}

void YamlReader::field(std::string_view key, int& v, common::Limits<int> lim) {
  const YAML::Node n = impl_->get(key);
  if (!n.IsDefined()) return;
  const int x = impl_->scalar<int>(key, n, "an integer");
  impl_->check(key, n, x, lim);
  v = x;
}

void YamlReader::field(std::string_view key, std::int64_t& v, common::Limits<std::int64_t> lim) {
  const YAML::Node n = impl_->get(key);
  if (!n.IsDefined()) return;
  const auto x = impl_->scalar<std::int64_t>(key, n, "an integer");
  if (!lim.contains(x)) impl_->check(key, n, static_cast<double>(x), common::Limits<double>{
      static_cast<double>(lim.min), static_cast<double>(lim.max)});
  v = x;
}

void YamlReader::field(std::string_view key, bool& v) {
  const YAML::Node n = impl_->get(key);
  if (n.IsDefined()) v = impl_->scalar<bool>(key, n, "true or false");
}

void YamlReader::field(std::string_view key, std::string& v) {
  const YAML::Node n = impl_->get(key);
  if (n.IsDefined()) v = impl_->text(key, n);
}

void YamlReader::field(std::string_view key, std::vector<double>& v, common::Limits<double> lim) {
  const YAML::Node n = impl_->get(key);
  if (n.IsDefined()) v = impl_->numbers(key, n, lim);
}

void YamlReader::field(std::string_view key, std::vector<std::string>& v) {
  const YAML::Node n = impl_->get(key);
  if (!n.IsDefined()) return;
  if (!n.IsSequence()) impl_->fail(key, n, "expected a list of strings");
  v.clear();
  for (const auto& item : n) v.push_back(impl_->text(key, item));
}

template <int N>
static Eigen::Matrix<double, N, 1> fixed_vector(YamlReader::Impl& impl, std::string_view key,
                                               const YAML::Node& n, common::Limits<double> lim) {
  const auto values = impl.numbers(key, n, lim);
  if (static_cast<int>(values.size()) != N)
    impl.fail(key, n, "expected " + std::to_string(N) + " numbers, got " +
                          std::to_string(values.size()));
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(values.data());
}

void YamlReader::field(std::string_view key, Eigen::Vector3d& v, common::Limits<double> lim) {
  const YAML::Node n = impl_->get(key);
  if (n.IsDefined()) v = fixed_vector<3>(*impl_, key, n, lim);
}

void YamlReader::field(std::string_view key, Eigen::Vector4d& v, common::Limits<double> lim) {
  const YAML::Node n = impl_->get(key);
  if (n.IsDefined()) v = fixed_vector<4>(*impl_, key, n, lim);
}

static Eigen::Isometry3d transform_from_rows(YamlReader::Impl& impl, std::string_view key,
                                             const YAML::Node& n) {
  if (!n.IsSequence() || n.size() != 4) impl.fail(key, n, "expected a 4x4 matrix (4 rows of 4)");
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    const auto row = fixed_vector<4>(impl, key, n[r], {});
    M.row(r) = row.transpose();
  }
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    impl.fail(key, n, "last row must be [0, 0, 0, 1]");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  // Calibration values are often rounded to 4 digits: accept small deviations, then snap.
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-2 || R.determinant() < 0)
    impl.fail(key, n, "rotation part is not a rotation matrix");
  // Snap only when needed, so that writing and re-reading a config is exact.
  const bool orthonormal = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-12;
  return common::make_isometry(orthonormal ? R : common::orthonormalize(R),
                               M.topRightCorner<3, 1>());
}

static Eigen::Isometry3d transform_from_map(YamlReader::Impl& impl, std::string_view key,
                                            const YAML::Node& n) {
  std::set<std::string> allowed = {"translation", "quaternion_xyzw"};
  for (const auto& kv : n)
    if (!allowed.count(kv.first.as<std::string>()))
      impl.fail(key, kv.first, "unknown key '" + kv.first.as<std::string>() +
                                   "' (expected translation, quaternion_xyzw)");
  if (!n["translation"] || !n["quaternion_xyzw"])
    impl.fail(key, n, "needs both translation and quaternion_xyzw");
  const Eigen::Vector3d t = fixed_vector<3>(impl, key, n["translation"], {});
  const Eigen::Vector4d q = fixed_vector<4>(impl, key, n["quaternion_xyzw"], {});
  if (std::abs(q.norm() - 1.0) > 1e-2) impl.fail(key, n, "quaternion must have unit norm");
  return common::make_isometry(Eigen::Quaterniond(q[3], q[0], q[1], q[2]), t);
}

void YamlReader::field(std::string_view key, Eigen::Isometry3d& v) {
  const YAML::Node n = impl_->get(key);
  if (!n.IsDefined()) return;
  v = n.IsMap() ? transform_from_map(*impl_, key, n) : transform_from_rows(*impl_, key, n);
}

void YamlReader::degrees(std::string_view key, double& rad, common::Limits<double> lim_deg) {
  double deg = rad * 180.0 / kPi;
  field(key, deg, lim_deg);
  rad = deg * kPi / 180.0;
}

void YamlReader::degrees(std::string_view key, std::vector<double>& rad,
                         common::Limits<double> lim_deg) {
  const YAML::Node n = impl_->get(key);
  if (!n.IsDefined()) return;
  rad = impl_->numbers(key, n, lim_deg);
  for (double& r : rad) r *= kPi / 180.0;
}

int YamlReader::read_choice(std::string_view key, const std::vector<std::string_view>& allowed) {
  const YAML::Node n = impl_->get(key);
  if (!n.IsDefined()) return -1;
  const auto value = impl_->scalar<std::string>(key, n, "a string");
  for (std::size_t i = 0; i < allowed.size(); ++i)
    if (allowed[i] == value) return static_cast<int>(i);
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + std::string(a);
  impl_->fail(key, n, "'" + value + "' is not one of " + list);
}

std::unique_ptr<YamlReader> YamlReader::enter(std::string_view key) {
  const YAML::Node n = impl_->get(key);
  if (!n.IsDefined()) return nullptr;
  if (!n.IsMap()) impl_->fail(key, n, "expected a mapping");
  auto impl = std::make_unique<Impl>();
  impl->node = n;
  impl->file = impl_->file;
  impl->path = impl_->key_path(key);
  impl->overridden = impl_->overridden;
  return std::make_unique<YamlReader>(std::move(impl));
}

int YamlReader::list_size(std::string_view key) {
  const YAML::Node n = impl_->get(key);
  if (!n.IsDefined()) return -1;
  if (!n.IsSequence()) impl_->fail(key, n, "expected a list");
  return static_cast<int>(n.size());
}

std::unique_ptr<YamlReader> YamlReader::enter_item(std::string_view key, int index) {
  const YAML::Node& self = impl_->node;
  const YAML::Node item = self[std::string(key)][index];
  const std::string item_key = std::string(key) + "[" + std::to_string(index) + "]";
  if (!item.IsMap()) impl_->fail(item_key, item, "expected a mapping");
  auto impl = std::make_unique<Impl>();
  impl->node = item;
  impl->file = impl_->file;
  impl->path = impl_->key_path(item_key);
  impl->overridden = impl_->overridden;
  return std::make_unique<YamlReader>(std::move(impl));
}

void YamlReader::require(bool ok, std::string_view key, std::string_view message) {
  if (ok) return;
  const YAML::Node& self = impl_->node;
  impl_->fail(key, self[std::string(key)], std::string(message));
}

void YamlReader::finish() {
  for (const auto& kv : impl_->node) {
    const auto key = kv.first.as<std::string>();
    if (!impl_->consumed.count(key)) impl_->fail(key, kv.first, "unknown key");
  }
}

// ---------------------------------------------------------------------------------------------
// Document

struct YamlDocument::Impl {
  YAML::Node root;
  std::string file;
  std::shared_ptr<std::set<std::string>> overridden = std::make_shared<std::set<std::string>>();
};

YamlDocument::YamlDocument(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
YamlDocument::~YamlDocument() = default;
YamlDocument::YamlDocument(YamlDocument&&) noexcept = default;
YamlDocument& YamlDocument::operator=(YamlDocument&&) noexcept = default;

YamlDocument YamlDocument::from_text(const std::string& text, const std::string& source_name) {
  auto impl = std::make_unique<Impl>();
  impl->file = source_name;
  try {
    impl->root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source_name, "(document)", e.mark.line + 1, e.msg);
  }
  if (impl->root.IsNull()) impl->root = YAML::Node(YAML::NodeType::Map);
  if (!impl->root.IsMap()) throw ConfigError(source_name, "(document)", 1, "expected a mapping");
  return YamlDocument(std::move(impl));
}

YamlDocument YamlDocument::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "(file)", -1, "cannot open the file");
  std::stringstream buf;
  buf << in.rdbuf();
  return from_text(buf.str(), path);
}

static std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream s(path);
  for (std::string part; std::getline(s, part, '.');) parts.push_back(part);
  return parts;
}

void YamlDocument::apply(const ConfigOverride& o) {
  const auto parts = split_path(o.key_path);
  if (parts.empty() || o.key_path.front() == '.' || o.key_path.back() == '.')
    throw ConfigError("--set", o.key_path, 0, "malformed key path");
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set", o.key_path, 0, "cannot parse value '" + o.value + "'");
  }
  YAML::Node cur = impl_->root;
  std::string reader_path;  // the path as the reader names it (cameras[1].topic)
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto& p = parts[i];
    const bool is_index = !p.empty() && p.find_first_not_of("0123456789") == std::string::npos;
    YAML::Node next;
    if (cur.IsSequence() && is_index) {
      const std::size_t idx = std::stoul(p);
      if (idx >= cur.size()) throw ConfigError("--set", o.key_path, 0, "list index out of range");
      reader_path += "[" + p + "]";
      next = cur[idx];
    } else {
      if (!cur.IsMap() && cur.IsDefined() && !cur.IsNull())
        throw ConfigError("--set", o.key_path, 0, "'" + p + "' is inside a non-mapping value");
      reader_path += (reader_path.empty() ? "" : ".") + p;
      next = cur[p];
    }
    if (i + 1 == parts.size()) {
      next = value;
    }
    cur.reset(next);
  }
  impl_->overridden->insert(reader_path);
}

std::unique_ptr<YamlReader> YamlDocument::reader() const {
  auto impl = std::make_unique<YamlReader::Impl>();
  impl->node = impl_->root;
  impl->file = impl_->file;
  impl->overridden = impl_->overridden;
  return std::make_unique<YamlReader>(std::move(impl));
}

}  // namespace emvlio::io
