#pragma once
/// \file core/record.hpp
/// Results as named figures. Every run, table, design and study of the library gives its
/// figures as a Record, named once in the library; the command-line tool writes a Record as a
/// JSON object and the Python module as a dict, so the two front ends present the same figures
/// under the same names and cannot disagree.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace underact {

/// An ordered list of named values. A value is a number (NaN where it is undefined: null in
/// JSON, None in Python), an integer, a flag, a text, a list of numbers, of integers or of texts, a
/// list of lists of numbers, a nested record, or a list of records. Setting a name again replaces
/// its value (a record is a mapping).
class Record {
 public:
  enum class Kind { Number, Integer, Flag, Text, Numbers, Integers, Texts, Rows, Nested, List };
  struct Entry;

  Record();
  Record(const Record&);
  Record(Record&&) noexcept;
  Record& operator=(const Record&);
  Record& operator=(Record&&) noexcept;
  ~Record();

  Record& number(const std::string& name, double value);
  Record& integer(const std::string& name, long value);
  Record& flag(const std::string& name, bool value);
  Record& text(const std::string& name, std::string value);
  Record& numbers(const std::string& name, std::vector<double> values);
  Record& integers(const std::string& name, std::vector<long> values);
  Record& texts(const std::string& name, std::vector<std::string> values);
  /// A list of lists of numbers (e.g. complex numbers as [real, imaginary]).
  Record& rows(const std::string& name, std::vector<std::vector<double>> rows);
  /// One number per name, as a nested record `name: {names[k]: values[k]}`.
  Record& per_name(const std::string& name, const Eigen::VectorXd& values,
                   const std::vector<std::string>& names);
  /// The nested record under `name` (created empty where absent), to fill.
  Record& nested(const std::string& name);
  /// Appends an empty record to the list under `name` (created where absent) and returns it.
  Record& append(const std::string& name);
  /// Sets every entry of `other` here, in its order (replacing those of the same names).
  Record& update(const Record& other);

  const std::vector<Entry>& entries() const { return entries_; }
  bool empty() const { return entries_.empty(); }
  /// The entry of `name`, or nullptr.
  const Entry* find(const std::string& name) const;

 private:
  Entry& slot(const std::string& name, Kind kind);
  std::vector<Entry> entries_;
};

/// One named value of a Record; the fields that its kind uses are set.
struct Record::Entry {
  std::string name;
  Kind kind = Kind::Number;
  double value = 0.0;                     ///< Number
  long count = 0;                         ///< Integer
  bool flag = false;                      ///< Flag
  std::string text;                       ///< Text
  std::vector<double> values;             ///< Numbers
  std::vector<long> counts;               ///< Integers
  std::vector<std::string> texts;         ///< Texts
  std::vector<std::vector<double>> rows;  ///< Rows
  std::vector<Record> records;            ///< Nested (one), List (any number)
};

}  // namespace underact
