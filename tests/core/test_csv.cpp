#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "basin/core/csv.hpp"

namespace basin {
namespace {

// The cells: text as is or quoted (quotes doubled), numbers in their printf format and empty
// when not finite, integers of every width and sign, flags, empty and the `_if` forms.
TEST(Csv, CellsAreWrittenAsTheResultFilesWriteThem) {
  CsvWriter csv("a,b,c,d,e,f,g,h,i,j,k,l,m");
  const double inf = std::numeric_limits<double>::infinity();
  csv.text("jug").text("moved 0.2 m, then \"dropped\"").text("two\nlines").number(0.1234567).number(2.5, "%.4f");
  csv.number(std::nan("")).number(-inf).integer(-3).integer(std::uint64_t{18446744073709551615ULL});
  csv.flag(true).flag(false).empty().number_if(false, 1.0);
  csv.end_row();
  csv.integer_if(true, std::size_t{7}).integer_if(false, 7).flag_if(true, false).flag_if(false, true);
  csv.number_if(true, 1e-7).number(1e300, "%.9g").text("").text(",").text("\"").number(-0.0).integer(0).number(123456789.0);
  csv.text("x").end_row();
  EXPECT_EQ(csv.str(),
            "a,b,c,d,e,f,g,h,i,j,k,l,m\n"
            "jug,\"moved 0.2 m, then \"\"dropped\"\"\",\"two\nlines\",0.123457,2.5000,,,-3,18446744073709551615,1,0,,\n"
            "7,,0,,1e-07,1e+300,,\",\",\"\"\"\",-0,0,1.23457e+08,x\n");
  EXPECT_EQ(csv_number(0.5), "0.5");
  EXPECT_EQ(csv_field("plain"), "plain");
}

// A table without rows is its header; a row of the wrong width is refused and not written.
TEST(Csv, RowsHaveTheHeadersWidth) {
  CsvWriter csv("x,y");
  EXPECT_EQ(csv.str(), "x,y\n");
  csv.integer(1);
  EXPECT_THROW(csv.end_row(), std::logic_error);
  CsvWriter wide("x,y");
  wide.integer(1).integer(2).integer(3);
  EXPECT_THROW(wide.end_row(), std::logic_error);
  EXPECT_EQ(wide.str(), "x,y\n");
  CsvWriter one("only");
  one.text("a").end_row();
  one.empty().end_row();
  EXPECT_EQ(one.str(), "only\na\n\n");
}

}  // namespace
}  // namespace basin
