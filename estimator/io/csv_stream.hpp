#pragma once
// One time-stamped csv stream (`stamp_ns,...` a line; '#' lines and blank lines skipped), as
// the sequence-folder and ASL readers read them: only the head line is held, its stamp must
// increase, and every error names the file and line.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "estimator/common/time.hpp"

namespace emvlio::io {

class CsvStream {
 public:
  // Throws std::runtime_error naming the file when it is missing or not a regular file.
  CsvStream(std::filesystem::path csv, int rank);
  bool has_head() const { return has_head_; }
  common::Timestamp stamp() const { return stamp_; }
  int rank() const { return rank_; }
  // The head line after its stamp's comma.
  const std::string& rest() const { return rest_; }
  int line() const { return line_; }
  const std::filesystem::path& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const;
  // The rest split at commas, each column with its surrounding blanks trimmed.
  std::vector<std::string_view> columns() const;
  // The columns as numbers: exactly `count` of them, or at least `count` when `at_least`.
  std::vector<double> numbers(std::size_t count, bool at_least = false) const;
  void advance();
  std::optional<common::Timestamp> first() const;

 private:
  std::filesystem::path path_;
  int rank_;
  std::ifstream in_;
  int line_ = 0;
  bool has_head_ = false, seen_ = false;
  common::Timestamp stamp_ = 0, first_ = 0;
  std::string rest_;
};

// The last stamp of a csv (for time_span), read from its tail; nullopt for none.
std::optional<common::Timestamp> last_csv_stamp(const std::filesystem::path& csv);

// [first stamp of any stream, last stamp of any stream], or {0, 0} when they hold none.
std::pair<common::Timestamp, common::Timestamp> csv_time_span(const std::vector<CsvStream>& streams);

// Of several streams, the one whose head comes first (ties: the earlier in the list, so the
// lower rank when the list is in rank order); nullptr when all are done.
CsvStream* earliest_head(std::vector<CsvStream>& streams);

}  // namespace emvlio::io
