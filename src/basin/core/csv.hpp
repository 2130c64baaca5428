// basin/core/csv.hpp — the CSV tables basin writes (results, audits, benchmark summaries).
//
// One writer for every table: a header line of column names, then rows of cells separated
// by commas, each line ended by '\n'. A text cell is written as it is, or quoted (quotes
// doubled) when it holds a comma, a quote or a newline (RFC 4180); a number in a printf
// format ("%.6g" by default) and empty when it is not finite; an integer in decimal; a flag
// as 1 or 0. Readers tell "undefined" by an empty cell.
#pragma once

#include <cstddef>
#include <string>
#include <type_traits>

namespace basin {

/// A number as a CSV cell: in printf `format`, empty when it is not finite.
std::string csv_number(double x, const char* format = "%.6g");
/// A text as a CSV cell: as it is, or quoted (quotes doubled) when it holds a comma, a quote
/// or a newline.
std::string csv_field(const std::string& text);

/// A table built row by row: cells left to right, each row ended by end_row(). The `_if`
/// forms write an empty cell when `present` is false.
class CsvWriter {
 public:
  /// `header`: the column names, comma separated, written as they are.
  explicit CsvWriter(const std::string& header);

  CsvWriter& text(const std::string& text) { return cell(csv_field(text)); }
  CsvWriter& number(double x, const char* format = "%.6g") { return cell(csv_number(x, format)); }
  template <class Int>
  CsvWriter& integer(Int i) {
    static_assert(std::is_integral_v<Int> && !std::is_same_v<Int, bool>, "integer() takes an integer");
    return cell(std::to_string(i));
  }
  CsvWriter& flag(bool b) { return cell(b ? "1" : "0"); }
  CsvWriter& empty() { return cell(""); }

  CsvWriter& number_if(bool present, double x, const char* format = "%.6g") {
    return present ? number(x, format) : empty();
  }
  template <class Int>
  CsvWriter& integer_if(bool present, Int i) {
    return present ? integer(i) : empty();
  }
  CsvWriter& flag_if(bool present, bool b) { return present ? flag(b) : empty(); }

  /// Ends the row. Throws std::logic_error when it holds fewer or more cells than the header
  /// has columns.
  void end_row();
  /// The table so far: the header and the rows ended.
  const std::string& str() const { return table_; }

 private:
  CsvWriter& cell(const std::string& text);
  std::string table_;
  std::string row_;
  std::size_t columns_ = 0;
  std::size_t cells_ = 0;
};

}  // namespace basin
