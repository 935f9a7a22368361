// One vocabulary: every enumeration's name table round-trips and names each enumerator once,
// and the model format's documentation lists exactly the element kinds and keys the reader
// accepts (docs/model_format.md, "Element kinds", against io::element_schemas()).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "underact/control/controller.hpp"
#include "underact/design/gain_design.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/studies/pendulum.hpp"

using namespace underact;

namespace {

template <class E>
void expect_round_trip(int count) {
  std::set<std::string> seen;
  int entries = 0;
  for (const auto& [value, name] : NameTable<E>::entries) {
    ++entries;
    EXPECT_TRUE(seen.insert(name).second) << "the name '" << name << "' is given twice";
    EXPECT_EQ(parse_name<E>(name, "f"), value) << name;
    EXPECT_STREQ(name_of(value), name);
  }
  EXPECT_EQ(entries, count) << "an enumerator without a name, or one named twice";
  try {
    parse_name<E>("no such name", "the.field");
    ADD_FAILURE() << "an unknown name was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "the.field");
    EXPECT_NE(e.description().find("(got 'no such name')"), std::string::npos) << e.what();
    EXPECT_NE(e.description().find(name_choices<E>()), std::string::npos) << e.what();
  }
}

// The rows of the "Element kinds" table: the kind (the first `...` of the row) and the keys (the
// `...` of the fields column outside parentheses).
std::vector<std::pair<std::string, std::vector<std::string>>> documented_kinds() {
  std::ifstream in(std::string(UNDERACT_DOCS_DIR) + "/model_format.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const size_t start = doc.find("## Element kinds");
  const size_t end = doc.find("\n## ", start + 1);
  std::istringstream table(doc.substr(start, end - start));
  std::vector<std::pair<std::string, std::vector<std::string>>> rows;
  for (std::string line; std::getline(table, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    // the columns, "\|" inside a cell not being a separator
    std::vector<std::string> cols;
    std::string cur;
    for (size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|' && line[i - 1] != '\\') {
        cols.push_back(cur);
        cur.clear();
      } else {
        cur += line[i];
      }
    }
    if (cols.size() < 2) continue;
    const std::regex code("`([a-z_0-9]+)`");
    std::smatch m;
    std::regex_search(cols[0], m, code);
    std::vector<std::string> keys;
    int depth = 0;
    std::string outside;
    for (char c : cols[1]) {
      if (c == '(') ++depth;
      if (depth == 0) outside += c;
      if (c == ')') --depth;
    }
    for (std::sregex_iterator it(outside.begin(), outside.end(), code), e; it != e; ++it)
      keys.push_back((*it)[1]);
    rows.emplace_back(m[1], keys);
  }
  return rows;
}

}  // namespace

TEST(Vocabulary, EveryNameTableRoundTrips) {
  expect_round_trip<Status>(12);
  expect_round_trip<Formulation>(2);
  expect_round_trip<DiscretisationKind>(3);
  expect_round_trip<ServoConstraints>(4);
  expect_round_trip<GainSchedule>(2);
  expect_round_trip<LinearSolver>(3);
  expect_round_trip<Integrator>(2);
  expect_round_trip<GainMethod>(2);
  expect_round_trip<PendulumModel>(2);
  expect_round_trip<ElementKind>(31);
}

TEST(Vocabulary, TheReaderReadsEveryElementKind) {
  const auto& schemas = io::element_schemas();
  ASSERT_EQ(schemas.size(), names_of<ElementKind>().size());
  for (size_t i = 0; i < schemas.size(); ++i)
    EXPECT_EQ(name_of(schemas[i].kind), names_of<ElementKind>()[i]) << "in the table's order";
}

TEST(Vocabulary, TheModelFormatDocumentsEveryKindWithItsKeys) {
  const auto rows = documented_kinds();
  const auto& schemas = io::element_schemas();
  ASSERT_EQ(rows.size(), schemas.size()) << "docs/model_format.md's table has " << rows.size()
                                         << " kinds, the reader " << schemas.size();
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].first, name_of(schemas[i].kind)) << "row " << i + 1;
    EXPECT_EQ(rows[i].second, schemas[i].keys) << "the keys of " << rows[i].first;
  }
}
