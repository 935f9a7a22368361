#pragma once
/// \file core/names.hpp
/// One name table per enumeration: the words by which the file formats, the command line, the
/// Python module and the messages name an enumerator, spelled once. Each enumeration declares
/// its table beside itself by specialising NameTable; these functions read it.
///
///   template <> struct NameTable<Integrator> {
///     static constexpr std::pair<Integrator, const char*> entries[] = {
///         {Integrator::RK4, "rk4"}, {Integrator::DormandPrince45, "dopri45"}};
///   };
///   name_of(Integrator::RK4) == "rk4";  parse_name<Integrator>("dopri45", "integrator");

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "underact/core/error.hpp"

namespace underact {

/// The names of the enumerators of E (specialised next to each enumeration): a static array
/// `entries` of {enumerator, name} pairs, every enumerator once, in the order of the docs.
template <class E>
struct NameTable;

/// The name of `e`.
template <class E>
const char* name_of(E e) {
  for (const auto& [v, n] : NameTable<E>::entries)
    if (v == e) return n;
  return "?";
}

/// Every name of E, in the table's order.
template <class E>
std::vector<std::string> names_of() {
  std::vector<std::string> out;
  for (const auto& entry : NameTable<E>::entries) out.emplace_back(entry.second);
  return out;
}

/// "a, b or c": E's names as a message lists them.
template <class E>
std::string name_choices() {
  const std::vector<std::string> n = names_of<E>();
  std::string s;
  for (size_t i = 0; i < n.size(); ++i)
    s += (i == 0 ? "" : i + 1 == n.size() ? " or " : ", ") + n[i];
  return s;
}

/// The enumerator named `text`; otherwise throws underact::Error naming `field`:
/// "must be a, b or c (got 'x')".
template <class E>
E parse_name(std::string_view text, const std::string& field) {
  for (const auto& [v, n] : NameTable<E>::entries)
    if (text == n) return v;
  throw Error("must be " + name_choices<E>() + " (got '" + excerpt(text) + "')", field);
}

}  // namespace underact
