// Numeric CSV tables (`time,vtrans,vrot` odometry, `time,x,y[,th]` ground truth): the row
// parsing those readers share, so that blank lines, the optional header, the column count and
// every value are checked the same way, each failure naming the file and line.
#pragma once

#include <string>
#include <vector>

namespace ratslam {

struct NumericCsvRow {
  int line = 0;                     //!< 1-based line in the text
  std::vector<std::string> fields;  //!< as written (trimmed)
  std::vector<double> values;       //!< fields parsed, all finite
};

//! Rows of `text` with between min_columns and columns.size() fields, each a finite number.
//! Blank lines are skipped; a first row whose fields are the leading column names is a header.
//! columns_text says the layout in errors ("time,x,y[,th]"). Throws InputError
//! "<source_name>:<line>: ..." for a wrong field count, a non-number or a non-finite value.
std::vector<NumericCsvRow> parse_numeric_csv(const std::string& text,
                                             const std::string& source_name,
                                             const std::vector<std::string>& columns,
                                             std::size_t min_columns,
                                             const std::string& columns_text);

//! Throws InputError "<source_name>:<line>: <what>".
[[noreturn]] void fail_at_line(const std::string& source_name, int line, const std::string& what);

}  // namespace ratslam
