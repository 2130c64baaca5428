#include "basin/core/csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace basin {

std::string csv_number(double x, const char* format) {
  if (!std::isfinite(x)) return "";
  char b[64];
  std::snprintf(b, sizeof b, format, x);
  return b;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

CsvWriter::CsvWriter(const std::string& header)
    : table_(header + "\n"), columns_(1 + static_cast<std::size_t>(std::count(header.begin(), header.end(), ','))) {}

CsvWriter& CsvWriter::cell(const std::string& text) {
  if (cells_ > 0) row_ += ',';
  row_ += text;
  ++cells_;
  return *this;
}

void CsvWriter::end_row() {
  if (cells_ != columns_)
    throw std::logic_error("CsvWriter: a row of " + std::to_string(cells_) + " cells under a header of " +
                           std::to_string(columns_) + " columns");
  table_ += row_;
  table_ += '\n';
  row_.clear();
  cells_ = 0;
}

}  // namespace basin
