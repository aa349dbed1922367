#include "estimator/io/trajectory_io.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/stat.h>

#include "estimator/io/atomic_file.hpp"

namespace emvlio::io {

using common::StampedPose;
using common::Timestamp;

TrajectoryFormatError::TrajectoryFormatError(std::string file, int line, const std::string& message)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                         message),
      file_(std::move(file)),
      line_(line) {}

namespace {

constexpr Timestamp kMaxWholeSeconds = 9'000'000'000;  // keeps seconds * 1e9 inside int64

// A line's fields, split at whitespace (and at commas when `commas`: "a, b" is two fields).
std::vector<std::string> split_fields(const std::string& line, bool commas) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (std::isspace(static_cast<unsigned char>(c)) || (commas && c == ',')) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool parse_double(const std::string& text, double& v) {
  if (text.empty()) return false;
  char* end = nullptr;
  v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(v);
}

bool is_skippable(const std::string& line) {
  for (char c : line) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    return c == '#';
  }
  return true;  // blank
}

std::ifstream open_or_throw(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) throw TrajectoryFormatError(path, 0, "not a regular file");
  std::ifstream in(path);
  if (!in) throw TrajectoryFormatError(path, 0, "cannot open the file");
  return in;
}

// Parses all fields as doubles or throws naming the field.
std::vector<double> numbers(const std::vector<std::string>& fields, std::size_t first,
                            const std::string& source, int line) {
  std::vector<double> v(fields.size() - first);
  for (std::size_t i = first; i < fields.size(); ++i)
    if (!parse_double(fields[i], v[i - first]))
      throw TrajectoryFormatError(
          source, line,
          "field " + std::to_string(i + 1) + " '" + fields[i] + "' is not a finite number");
  return v;
}

Eigen::Quaterniond normalized_quaternion(double qx, double qy, double qz, double qw,
                                         const std::string& source, int line) {
  Eigen::Quaterniond q(qw, qx, qy, qz);
  const double n = q.norm();
  if (!(n > 1e-12)) throw TrajectoryFormatError(source, line, "quaternion has zero norm");
  q.coeffs() /= n;
  return q;
}

StampedPose make_pose(Timestamp stamp, const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  StampedPose p;
  p.stamp = stamp;
  p.T_world_imu.linear() = q.toRotationMatrix();
  p.T_world_imu.translation() = t;
  return p;
}

// Enforces strictly increasing stamps, remembering where the previous one was.
class MonotonicCheck {
 public:
  explicit MonotonicCheck(const std::string& source) : source_(source) {}
  void check(Timestamp stamp, int line) {
    if (prev_line_ > 0 && stamp <= prev_)
      throw TrajectoryFormatError(source_, line,
                                  "timestamp " + format_seconds(stamp) +
                                      " s does not increase (previous " + format_seconds(prev_) +
                                      " s at line " + std::to_string(prev_line_) + ")");
    prev_ = stamp;
    prev_line_ = line;
  }

 private:
  const std::string& source_;
  Timestamp prev_ = 0;
  int prev_line_ = 0;
};

// Calls f(fields, line_number) for each non-comment, non-blank line.
template <class F>
void for_each_record(std::istream& in, bool commas, F f) {
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (is_skippable(line)) continue;
    f(split_fields(line, commas), n);
  }
}

void expect_count(const std::vector<std::string>& fields, std::size_t count, const char* what,
                  const std::string& source, int line) {
  if (fields.size() != count)
    throw TrajectoryFormatError(source, line,
                                "expected " + std::to_string(count) + " fields (" + what +
                                    "), found " + std::to_string(fields.size()));
}

std::string format_double(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace


bool parse_seconds(const std::string& text, Timestamp& stamp) {
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
  std::string digits;
  long point = -1;  // digits before the decimal point
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (std::isdigit(static_cast<unsigned char>(c))) {
      digits.push_back(c);
    } else if (c == '.' && point < 0) {
      point = static_cast<long>(digits.size());
    } else {
      break;
    }
  }
  if (digits.empty()) return false;
  if (point < 0) point = static_cast<long>(digits.size());
  if (i < text.size()) {  // exponent
    if (text[i] != 'e' && text[i] != 'E') return false;
    char* end = nullptr;
    const long exp = std::strtol(text.c_str() + i + 1, &end, 10);
    if (end != text.c_str() + text.size() || i + 1 == text.size() || exp > 30 || exp < -400)
      return false;
    point += exp;
  }
  // Value = 0.digits * 10^point. Whole seconds: digits[0, point); ns: the next nine digits;
  // the tenth decides rounding (half away from zero).
  auto digit_at = [&](long k) {
    return (k >= 0 && k < static_cast<long>(digits.size())) ? digits[k] - '0' : 0;
  };
  Timestamp whole = 0;
  for (long k = 0; k < point; ++k) {
    whole = whole * 10 + digit_at(k);
    if (whole > kMaxWholeSeconds) return false;
  }
  Timestamp ns = 0;
  for (long k = point; k < point + 9; ++k) ns = ns * 10 + digit_at(k);
  if (digit_at(point + 9) >= 5) ++ns;
  stamp = whole * common::kNanosPerSecond + ns;
  if (negative) stamp = -stamp;
  return true;
}

// ---- TUM -----------------------------------------------------------------------------------

Trajectory parse_tum(std::istream& in, const std::string& source) {
  Trajectory out;
  MonotonicCheck mono(source);
  for_each_record(in, false, [&](const std::vector<std::string>& f, int line) {
    expect_count(f, 8, "t tx ty tz qx qy qz qw", source, line);
    Timestamp stamp = 0;
    if (!parse_seconds(f[0], stamp))
      throw TrajectoryFormatError(source, line, "field 1 '" + f[0] + "' is not a timestamp");
    const std::vector<double> v = numbers(f, 1, source, line);
    mono.check(stamp, line);
    out.push_back(make_pose(stamp, normalized_quaternion(v[3], v[4], v[5], v[6], source, line),
                            Eigen::Vector3d(v[0], v[1], v[2])));
  });
  return out;
}

Trajectory read_tum(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  return parse_tum(in, path);
}

void write_tum(std::ostream& out, const Trajectory& trajectory) {
  out << "# timestamp tx ty tz qx qy qz qw\n";
  for (const StampedPose& p : trajectory) {
    const Eigen::Quaterniond q(p.T_world_imu.linear());
    const Eigen::Vector3d t = p.T_world_imu.translation();
    out << format_seconds(p.stamp);
    for (double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()})
      out << ' ' << format_double(v);
    out << '\n';
  }
}

void write_tum(const std::string& path, const Trajectory& trajectory) {
  std::ostringstream s;
  write_tum(s, trajectory);
  write_file_atomically(path, s.str());
}

// ---- KITTI ---------------------------------------------------------------------------------

Trajectory parse_kitti(std::istream& in, const std::string& source) {
  Trajectory out;
  for_each_record(in, false, [&](const std::vector<std::string>& f, int line) {
    expect_count(f, 12, "3x4 row-major [R | t]", source, line);
    const std::vector<double> v = numbers(f, 0, source, line);
    Eigen::Matrix3d R;
    R << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
    // evo uses what it reads (inverting by transposing, as we do); we insist on a rotation so
    // that inverse is valid. KITTI's own files print 7 significant digits ("%e"), which leaves
    // |R^T R - I| entries near 1e-6: the tolerance sits well above that.
    const double orth_error =
        (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(orth_error < 1e-4) || R.determinant() < 0)
      throw TrajectoryFormatError(source, line, "the 3x3 part is not a rotation matrix");
    StampedPose p;
    p.stamp = static_cast<Timestamp>(out.size()) * common::kNanosPerSecond;
    p.T_world_imu.linear() = R;
    p.T_world_imu.translation() = Eigen::Vector3d(v[3], v[7], v[11]);
    out.push_back(p);
  });
  return out;
}

std::vector<Timestamp> parse_kitti_times(std::istream& in, const std::string& source) {
  std::vector<Timestamp> out;
  MonotonicCheck mono(source);
  for_each_record(in, false, [&](const std::vector<std::string>& f, int line) {
    expect_count(f, 1, "time in seconds", source, line);
    Timestamp stamp = 0;
    if (!parse_seconds(f[0], stamp))
      throw TrajectoryFormatError(source, line, "'" + f[0] + "' is not a time in seconds");
    mono.check(stamp, line);
    out.push_back(stamp);
  });
  return out;
}

std::vector<Timestamp> read_kitti_times(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  return parse_kitti_times(in, path);
}

Trajectory read_kitti(const std::string& path, const std::string& times_path) {
  std::ifstream in = open_or_throw(path);
  Trajectory out = parse_kitti(in, path);
  if (times_path.empty()) return out;
  const std::vector<Timestamp> stamps = read_kitti_times(times_path);
  if (stamps.size() != out.size())
    throw TrajectoryFormatError(times_path, 0,
                                "has " + std::to_string(stamps.size()) + " times but " + path +
                                    " has " + std::to_string(out.size()) + " poses");
  for (std::size_t i = 0; i < out.size(); ++i) out[i].stamp = stamps[i];
  return out;
}

void write_kitti(std::ostream& out, const Trajectory& trajectory) {
  for (const StampedPose& p : trajectory) {
    const Eigen::Matrix<double, 3, 4> M = p.T_world_imu.matrix().topRows<3>();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) out << (r + c == 0 ? "" : " ") << format_double(M(r, c));
    out << '\n';
  }
}

void write_kitti(const std::string& path, const Trajectory& trajectory) {
  std::ostringstream s;
  write_kitti(s, trajectory);
  write_file_atomically(path, s.str());
}

void write_kitti_times(const std::string& path, const Trajectory& trajectory) {
  std::ostringstream s;
  for (const StampedPose& p : trajectory) s << format_seconds(p.stamp) << '\n';
  write_file_atomically(path, s.str());
}

// ---- Newer College -------------------------------------------------------------------------

Trajectory parse_newer_college_csv(std::istream& in, const std::string& source) {
  Trajectory out;
  MonotonicCheck mono(source);
  for_each_record(in, true, [&](const std::vector<std::string>& f, int line) {
    expect_count(f, 9, "sec,nsec,x,y,z,qx,qy,qz,qw", source, line);
    char* end = nullptr;
    const long long sec = std::strtoll(f[0].c_str(), &end, 10);
    if (end != f[0].c_str() + f[0].size() || sec < 0 || sec > kMaxWholeSeconds)
      throw TrajectoryFormatError(source, line, "field 1 (sec) '" + f[0] + "' is not valid");
    const long long nsec = std::strtoll(f[1].c_str(), &end, 10);
    if (end != f[1].c_str() + f[1].size() || nsec < 0 || nsec >= common::kNanosPerSecond)
      throw TrajectoryFormatError(source, line, "field 2 (nsec) '" + f[1] + "' is not in [0, 1e9)");
    const std::vector<double> v = numbers(f, 2, source, line);
    const Timestamp stamp = sec * common::kNanosPerSecond + nsec;
    mono.check(stamp, line);
    out.push_back(make_pose(stamp, normalized_quaternion(v[3], v[4], v[5], v[6], source, line),
                            Eigen::Vector3d(v[0], v[1], v[2])));
  });
  return out;
}

Trajectory read_newer_college_csv(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  return parse_newer_college_csv(in, path);
}

Trajectory read_trajectory(const std::string& path, TrajectoryFormat format,
                           const std::string& times_path) {
  switch (format) {
    case TrajectoryFormat::kTum:
      return read_tum(path);
    case TrajectoryFormat::kKitti:
      return read_kitti(path, times_path);
    case TrajectoryFormat::kNewerCollegeCsv:
      return read_newer_college_csv(path);
  }
  throw std::invalid_argument("read_trajectory: unknown format");
}

// ---- frame offsets -------------------------------------------------------------------------

Trajectory change_body_frame(const Trajectory& trajectory, const Eigen::Isometry3d& T_body_new) {
  Trajectory out = trajectory;
  for (StampedPose& p : out) p.T_world_imu = p.T_world_imu * T_body_new;
  return out;
}

Trajectory change_world_frame(const Eigen::Isometry3d& T_newworld_world,
                              const Trajectory& trajectory) {
  Trajectory out = trajectory;
  for (StampedPose& p : out) p.T_world_imu = T_newworld_world * p.T_world_imu;
  return out;
}

Trajectory groundtruth_to_imu(const Trajectory& groundtruth,
                              const Eigen::Isometry3d& T_imu_groundtruth) {
  return change_body_frame(groundtruth, T_imu_groundtruth.inverse());
}

}  // namespace emvlio::io
