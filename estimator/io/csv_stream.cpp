#include "estimator/io/csv_stream.hpp"

#include <charconv>
#include <stdexcept>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/point_fields.hpp"

namespace emvlio::io {

namespace fs = std::filesystem;

namespace {

bool parse_stamp(std::string_view w, common::Timestamp& t) {
  const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), t);
  return ec == std::errc() && p == w.data() + w.size();
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

CsvStream::CsvStream(fs::path csv, int rank) : path_(std::move(csv)), rank_(rank) {
  if (!fs::exists(path_)) throw std::runtime_error(path_.string() + ": missing (the rig lists this stream)");
  require_regular_file(path_.string());
  in_.open(path_, std::ios::binary);
  if (!in_) throw std::runtime_error(path_.string() + ": missing (the rig lists this stream)");
  advance();
}

void CsvStream::fail(const std::string& what) const {
  throw std::runtime_error(path_.string() + ":" + std::to_string(line_) + ": " + what);
}

void CsvStream::advance() {
  has_head_ = false;
  std::string text;
  while (std::getline(in_, text)) {
    ++line_;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty() || text[0] == '#') continue;
    const auto comma = text.find(',');
    common::Timestamp t = 0;
    if (comma == std::string::npos || !parse_stamp(trimmed(std::string_view(text).substr(0, comma)), t))
      fail("expected 'stamp_ns,...', found '" + text.substr(0, 60) + "'");
    if (seen_ && t <= stamp_)
      fail("stamp " + std::to_string(t) + " ns is not after the previous one (" + std::to_string(stamp_) + " ns)");
    if (!seen_) first_ = t;
    seen_ = true;
    stamp_ = t;
    rest_ = text.substr(comma + 1);
    has_head_ = true;
    return;
  }
  if (in_.bad()) throw std::runtime_error(path_.string() + ": read error");
}

std::vector<std::string_view> CsvStream::columns() const {
  std::vector<std::string_view> cols;
  const std::string_view rest = rest_;
  for (std::size_t pos = 0; pos <= rest.size();) {
    const auto c = rest.find(',', pos);
    cols.push_back(trimmed(rest.substr(pos, c == std::string_view::npos ? std::string_view::npos : c - pos)));
    if (c == std::string_view::npos) break;
    pos = c + 1;
  }
  return cols;
}

std::vector<double> CsvStream::numbers(std::size_t count, bool at_least) const {
  const auto cols = columns();
  if (at_least ? cols.size() < count : cols.size() != count)
    fail("expected " + std::string(at_least ? "at least " : "") + std::to_string(count + 1) +
         " columns (stamp_ns and " + std::to_string(count) + " values), found " + std::to_string(cols.size() + 1));
  std::vector<double> v(count);
  for (std::size_t k = 0; k < count; ++k)
    if (!detail::parse_number(cols[k], v[k])) fail("'" + std::string(cols[k]) + "' is not a number");
  return v;
}

std::optional<common::Timestamp> CsvStream::first() const {
  return seen_ ? std::optional<common::Timestamp>(first_) : std::nullopt;
}

std::optional<common::Timestamp> last_csv_stamp(const fs::path& csv) {
  const std::string text = read_file(csv.string());
  std::size_t end = text.size();
  while (end > 0) {
    const std::size_t nl = text.rfind('\n', end - 1);
    const std::size_t start = nl == std::string::npos ? 0 : nl + 1;
    const std::string_view line(text.data() + start, end - start);
    const auto comma = line.find(',');
    common::Timestamp t = 0;
    if (!line.empty() && line[0] != '#' && comma != std::string_view::npos && parse_stamp(trimmed(line.substr(0, comma)), t))
      return t;
    if (start == 0) break;
    end = start - 1;
  }
  return std::nullopt;
}

std::pair<common::Timestamp, common::Timestamp> csv_time_span(const std::vector<CsvStream>& streams) {
  std::optional<common::Timestamp> lo, hi;
  for (const auto& s : streams) {
    const auto f = s.first();
    if (f && (!lo || *f < *lo)) lo = f;
    const auto l = last_csv_stamp(s.path());
    if (l && (!hi || *l > *hi)) hi = l;
  }
  return lo && hi ? std::make_pair(*lo, *hi) : std::make_pair(common::Timestamp{0}, common::Timestamp{0});
}

CsvStream* earliest_head(std::vector<CsvStream>& streams) {
  CsvStream* best = nullptr;
  for (auto& s : streams)
    if (s.has_head() && (!best || s.stamp() < best->stamp())) best = &s;
  return best;
}

}  // namespace emvlio::io
