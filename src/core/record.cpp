#include "underact/core/record.hpp"

namespace underact {

Record::Record() = default;
Record::Record(const Record&) = default;
Record::Record(Record&&) noexcept = default;
Record& Record::operator=(const Record&) = default;
Record& Record::operator=(Record&&) noexcept = default;
Record::~Record() = default;

Record::Entry& Record::slot(const std::string& name, Kind kind) {
  for (Entry& e : entries_)
    if (e.name == name) {
      e = Entry{};
      e.name = name;
      e.kind = kind;
      return e;
    }
  entries_.emplace_back();
  entries_.back().name = name;
  entries_.back().kind = kind;
  return entries_.back();
}

const Record::Entry* Record::find(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

Record& Record::number(const std::string& name, double value) {
  slot(name, Kind::Number).value = value;
  return *this;
}

Record& Record::integer(const std::string& name, long value) {
  slot(name, Kind::Integer).count = value;
  return *this;
}

Record& Record::flag(const std::string& name, bool value) {
  slot(name, Kind::Flag).flag = value;
  return *this;
}

Record& Record::text(const std::string& name, std::string value) {
  slot(name, Kind::Text).text = std::move(value);
  return *this;
}

Record& Record::numbers(const std::string& name, std::vector<double> values) {
  slot(name, Kind::Numbers).values = std::move(values);
  return *this;
}

Record& Record::integers(const std::string& name, std::vector<long> values) {
  slot(name, Kind::Integers).counts = std::move(values);
  return *this;
}

Record& Record::texts(const std::string& name, std::vector<std::string> values) {
  slot(name, Kind::Texts).texts = std::move(values);
  return *this;
}

Record& Record::rows(const std::string& name, std::vector<std::vector<double>> rows) {
  slot(name, Kind::Rows).rows = std::move(rows);
  return *this;
}

Record& Record::update(const Record& other) {
  for (const Entry& e : other.entries_) slot(e.name, e.kind) = e;
  return *this;
}

Record& Record::per_name(const std::string& name, const Eigen::VectorXd& values,
                         const std::vector<std::string>& names) {
  Record& r = nested(name);
  for (Eigen::Index k = 0; k < values.size(); ++k) r.number(names[size_t(k)], values[k]);
  return *this;
}

Record& Record::nested(const std::string& name) {
  for (Entry& e : entries_)
    if (e.name == name && e.kind == Kind::Nested) return e.records.front();
  Entry& e = slot(name, Kind::Nested);
  e.records.emplace_back();
  return e.records.front();
}

Record& Record::append(const std::string& name) {
  for (Entry& e : entries_)
    if (e.name == name && e.kind == Kind::List) return e.records.emplace_back();
  return slot(name, Kind::List).records.emplace_back();
}

}  // namespace underact
