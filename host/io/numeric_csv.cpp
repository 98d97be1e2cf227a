#include "io/numeric_csv.hpp"

#include <cmath>
#include <sstream>

#include "common/text_fields.hpp"
#include "io/frame_source.hpp"

namespace ratslam {

void fail_at_line(const std::string& source_name, int line, const std::string& what) {
  throw InputError(source_name + ":" + std::to_string(line) + ": " + what);
}

std::vector<NumericCsvRow> parse_numeric_csv(const std::string& text,
                                             const std::string& source_name,
                                             const std::vector<std::string>& columns,
                                             std::size_t min_columns,
                                             const std::string& columns_text) {
  const std::size_t max_columns = columns.size();
  const std::string counts = min_columns == max_columns ? std::to_string(max_columns)
                                                        : std::to_string(min_columns) + " or " +
                                                              std::to_string(max_columns);
  std::vector<NumericCsvRow> rows;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  bool first_row = true;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim_whitespace(raw);  // also drops the CR of CRLF files
    if (line.empty()) continue;
    NumericCsvRow row;
    row.line = line_no;
    row.fields = split_trimmed(line, ',');
    const std::size_t n = row.fields.size();
    const bool sized = n >= min_columns && n <= max_columns;
    bool header = first_row && sized;
    for (std::size_t i = 0; header && i < n; ++i) header = row.fields[i] == columns[i];
    first_row = false;
    if (header) continue;
    if (!sized)
      fail_at_line(
          source_name, line_no,
          "expected " + counts + " columns (" + columns_text + "), found " + std::to_string(n));
    row.values.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!parse_whole_double(row.fields[i], row.values[i]))
        fail_at_line(source_name, line_no,
                     "column '" + columns[i] + "': '" + row.fields[i] + "' is not a number");
      if (!std::isfinite(row.values[i]))
        fail_at_line(source_name, line_no,
                     "column '" + columns[i] + "': '" + row.fields[i] + "' is not finite");
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace ratslam
