#include "underact/io/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/io/text_file.hpp"

namespace underact::io {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  for (auto& s : out) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return out;
}

// A field as a finite number, else an error naming the file, the line and the column.
double parse_field(const std::string& field, const std::string& column, const std::string& path,
                   int line) {
  const char* b = field.c_str();
  char* e = nullptr;
  errno = 0;
  const double v = std::strtod(b, &e);
  if (e == b || *e != '\0' || errno == ERANGE || !std::isfinite(v))
    throw Error("not a finite number: '" + excerpt(field) + "'", excerpt(column), path, line);
  return v;
}

// Appends a sample's time, which must be later than the one before (an error naming the file,
// the line and the time's column otherwise).
void append_time(std::vector<double>& times, double t, const std::string& column,
                 const std::string& path, int line) {
  if (!times.empty() && !(t > times.back()))
    throw Error("time must increase strictly (previous " + std::to_string(times.back()) + ")",
                excerpt(column), path, line);
  times.push_back(t);
}

// The next row that is not blank or a comment, split into its fields, or false at the end; a
// row of another width than `width` (0: any) is an error naming the file and the line.
bool next_fields(std::istream& in, int& lineno, const std::string& path, size_t width,
                 std::vector<std::string>& fields) {
  std::string line;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    fields = split(line);
    if (width > 0 && fields.size() != width)
      throw Error(
          "expected " + std::to_string(width) + " fields, got " + std::to_string(fields.size()), "",
          path, lineno);
    return true;
  }
  return false;
}

}  // namespace

InputSeries read_input_csv(const std::string& path, const Model& model) {
  return read_input_csv_text(read_text_file(path, limits::kMaxCsvBytes), path, model);
}

InputSeries read_input_csv_text(const std::string& text, const std::string& path,
                                const Model& model) {
  std::istringstream in(text);
  int lineno = 0;
  std::vector<std::string> header;  // the first row that is not blank or a comment
  next_fields(in, lineno, path, 0, header);
  if (header.empty()) throw Error("empty file: expected a header 't,<input>,...'", "", path, 0);
  if (header[0] != "t")
    throw Error("first column must be 't' (time, s), got '" + excerpt(header[0]) + "'", "t", path,
                lineno);
  const int l = model.l();
  std::vector<int> column_of(header.size(), -1);
  std::vector<bool> seen(l, false);
  for (size_t c = 1; c < header.size(); ++c) {
    std::string name = header[c];
    if (name.rfind("u:", 0) == 0) name = name.substr(2);
    const int k = model.input_index(name);
    if (k < 0) {
      std::string list;
      for (const auto& s : model.input_names()) list += (list.empty() ? "" : ", ") + s;
      throw Error("unknown input column (the model's inputs are: " + list + ")", excerpt(header[c]),
                  path, lineno);
    }
    if (seen[k]) throw Error("column appears twice", excerpt(header[c]), path, lineno);
    seen[k] = true;
    column_of[c] = k;
  }
  for (int k = 0; k < l; ++k)
    if (!seen[k]) throw Error("missing input column", model.input_names()[k], path, lineno);

  InputSeries s;
  s.source = path;
  std::vector<std::vector<double>> rows;
  std::vector<std::string> f;
  while (next_fields(in, lineno, path, header.size(), f)) {
    std::vector<double> u(l);
    double t = 0.0;
    for (size_t c = 0; c < f.size(); ++c) {
      const double v = parse_field(f[c], header[c], path, lineno);
      if (c == 0)
        t = v;
      else
        u[column_of[c]] = v;
    }
    append_time(s.t, t, "t", path, lineno);
    rows.push_back(std::move(u));
  }
  if (s.t.size() < 2)
    throw Error("need at least two rows (a start and an end time)", "", path, lineno);
  s.u.resize(static_cast<Eigen::Index>(rows.size()), l);
  for (size_t i = 0; i < rows.size(); ++i)
    for (int k = 0; k < l; ++k) s.u(static_cast<Eigen::Index>(i), k) = rows[i][k];
  return s;
}

CsvSamples read_csv_samples(const std::string& path, const std::string& time_column,
                            const std::string& column) {
  std::istringstream in(read_text_file(path, limits::kMaxCsvBytes));
  int lineno = 0;
  std::vector<std::string> header;
  next_fields(in, lineno, path, 0, header);
  if (header.empty()) throw Error("empty file: expected a header naming the columns", "", path, 0);
  auto find = [&](const std::string& name) {
    for (size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return c;
    std::string list;
    for (const auto& h : header) list += (list.empty() ? "" : ", ") + excerpt(h);
    throw Error("no column '" + excerpt(name) + "' (the header has: " + list + ")", excerpt(name),
                path, lineno);
  };
  const size_t ct = find(time_column), cy = find(column);
  CsvSamples s;
  std::vector<std::string> f;
  while (next_fields(in, lineno, path, header.size(), f)) {
    const double v[2] = {parse_field(f[ct], header[ct], path, lineno),
                         parse_field(f[cy], header[cy], path, lineno)};
    append_time(s.t, v[0], time_column, path, lineno);
    s.y.push_back(v[1]);
  }
  if (s.t.size() < 2) throw Error("need at least two rows of samples", "", path, lineno);
  return s;
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : path_(path), columns_(header.size()) {
  refuse_pipe(path);
  errno = 0;
  out_.open(path);
  if (!out_) throw OutputError(system_reason("cannot write file"), "", path, 0);
  out_.precision(17);
  for (size_t i = 0; i < header.size(); ++i) out_ << (i ? "," : "") << header[i];
  out_ << '\n';
  flush();
}

void CsvWriter::flush() {
  errno = 0;
  out_.flush();
  if (!out_) throw OutputError(system_reason("could not write"), "", path_, 0);
}

void CsvWriter::row(const std::vector<double>& values) {
  if (values.size() != columns_)
    throw Error("CSV row has " + std::to_string(values.size()) + " values for " +
                    std::to_string(columns_) + " columns",
                "", path_, 0);
  for (size_t i = 0; i < values.size(); ++i) out_ << (i ? "," : "") << values[i];
  out_ << '\n';
  flush();
}

void CsvWriter::row(const std::vector<double>& values, const std::string& last) {
  if (values.size() + 1 != columns_)
    throw Error("CSV row has the wrong number of values", "", path_, 0);
  for (size_t i = 0; i < values.size(); ++i) out_ << values[i] << ',';
  out_ << last << '\n';
  flush();
}

CsvRowSink::CsvRowSink(std::string path, bool with_status)
    : path_(std::move(path)), with_status_(with_status) {}

void CsvRowSink::begin(const std::vector<std::string>& columns) {
  std::vector<std::string> header = columns;
  if (with_status_) header.push_back("status");
  writer_ = std::make_unique<CsvWriter>(path_, header);
}

void CsvRowSink::row(const std::vector<double>& values, Status status) {
  if (with_status_)
    writer_->row(values, name_of(status));
  else
    writer_->row(values);
  ++rows_;
}

}  // namespace underact::io
