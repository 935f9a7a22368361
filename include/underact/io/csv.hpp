#pragma once
/// \file io/csv.hpp
/// CSV input time series and a streaming CSV writer.

#include <Eigen/Core>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "underact/control/runs.hpp"
#include "underact/model/model.hpp"

namespace underact::io {

/// Input time series (runs.hpp); read_input_csv sets its source to the file's name.
using underact::InputSeries;

/// Reads a CSV with a header `t,<input>,...` naming every input of the model exactly once (in
/// any order). Throws underact::Error naming the file, line and column on a wrong or missing
/// column, a non-numeric field, a short row or non-increasing time.
/// The file is read up to limits::kMaxCsvBytes.
InputSeries read_input_csv(const std::string& path, const Model& model);
/// The same from the text of a file named `source`.
InputSeries read_input_csv_text(const std::string& text, const std::string& source,
                                const Model& model);

/// Two columns of a CSV of numbers with a header (a sampled reference: a planner's output):
/// `time_column` and `column`, named in the header. Throws underact::Error naming the file, the
/// line and the column on a missing column, a non-numeric field, a short row or a time that does
/// not increase strictly; at least two rows. The file is read up to limits::kMaxCsvBytes.
struct CsvSamples {
  std::vector<double> t, y;
};
CsvSamples read_csv_samples(const std::string& path, const std::string& time_column,
                            const std::string& column);

/// Writes a CSV row by row, flushing every row so that a run that stops early keeps what it
/// computed. Numbers are written with 17 significant digits. A row that cannot be written (a
/// full disk) throws io::OutputError.
class CsvWriter {
 public:
  /// Opens (truncates) `path` and writes the header; throws io::OutputError if it cannot.
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  /// Appends one row; `values` must have as many entries as the header.
  void row(const std::vector<double>& values);
  /// Appends one row whose last column is text (e.g. a status name).
  void row(const std::vector<double>& values, const std::string& last);
  const std::string& path() const { return path_; }

 private:
  void flush();
  std::string path_;
  size_t columns_;
  std::ofstream out_;
};

/// A run's rows (runs.hpp) to a CSV file, the status of each instant as its last column
/// `status` (unless `with_status` is false); the file is opened (truncated) when the run
/// begins.
class CsvRowSink final : public RowSink {
 public:
  explicit CsvRowSink(std::string path, bool with_status = true);
  void begin(const std::vector<std::string>& columns) override;
  void row(const std::vector<double>& values, Status status) override;
  const std::string& path() const { return path_; }
  long rows() const { return rows_; }

 private:
  std::string path_;
  bool with_status_;
  std::unique_ptr<CsvWriter> writer_;
  long rows_ = 0;
};

}  // namespace underact::io
