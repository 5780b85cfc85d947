// docs/input.md and the registry describe the same identifiers (both directions), with the
// same type, default and unit.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "input/registry.hpp"

namespace {

using namespace taifun::input;

struct Row {
  std::string type, default_value, unit;
};

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cur += '|';
      ++i;
    } else if (line[i] == '|') {
      while (!cur.empty() && cur.front() == ' ') cur.erase(0, 1);
      while (!cur.empty() && cur.back() == ' ') cur.pop_back();
      out.push_back(cur);
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  return out;
}

std::string unticked(const std::string& s) {
  if (s.size() >= 2 && s.front() == '`' && s.back() == '`') return s.substr(1, s.size() - 2);
  return s;
}

// Identifier rows of the tables: first cell is `Identifier`.
std::map<std::string, Row> doc_rows(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::map<std::string, Row> rows;
  std::string line;
  bool in_table = false;  // the identifier table follows the heading "## Identifiers"
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_table = line == "## Identifiers";
    if (!in_table || line.rfind("| `", 0) != 0) continue;
    const auto c = cells(line);
    if (c.size() < 4) continue;
    EXPECT_TRUE(rows.emplace(unticked(c[0]), Row{c[1], unticked(c[2]), c[3]}).second)
        << "duplicate row " << c[0];
  }
  return rows;
}

TEST(InputDocs, EveryIdentifierDocumentedAndViceVersa) {
  const auto rows = doc_rows(std::string(TAIFUN_SOURCE_DIR) + "/docs/input.md");
  for (const auto& s : registry()) {
    auto it = rows.find(s.identifier);
    if (it == rows.end()) {
      ADD_FAILURE() << "docs/input.md lacks '" << s.identifier << "'";
      continue;
    }
    std::string type(to_string(s.type));
    EXPECT_EQ(it->second.type.rfind(type, 0), 0u) << s.identifier << ": " << it->second.type;
    EXPECT_EQ(it->second.default_value, s.default_value) << s.identifier;
    EXPECT_EQ(it->second.unit, s.unit) << s.identifier;
  }
  for (const auto& [id, row] : rows) {
    bool known = false;
    for (const auto& s : registry()) known = known || s.identifier == id;
    EXPECT_TRUE(known) << "docs/input.md documents unknown identifier '" << id << "'";
  }
  EXPECT_EQ(rows.size(), registry().size());
}

// The committed table of docs/input.md is exactly what the registry generates. With
// TAIFUN_UPDATE_DOCS=1 the test rewrites the generated part (temporary file + rename) instead.
TEST(InputDocs, GeneratedTableIsCurrent) {
  const std::string path = std::string(TAIFUN_SOURCE_DIR) + "/docs/input.md";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << "cannot open " << path;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string doc = buffer.str();
  const std::string begin_mark = "<!-- BEGIN generated table",
                    end_mark = "<!-- END generated table -->";
  const auto b = doc.find(begin_mark);
  ASSERT_NE(b, std::string::npos) << path << " lacks the marker '" << begin_mark << "'";
  const auto first = doc.find("-->\n", b);
  ASSERT_NE(first, std::string::npos);
  const auto start = first + 4;
  const auto end = doc.find(end_mark, start);
  ASSERT_NE(end, std::string::npos) << path << " lacks the marker '" << end_mark << "'";
  const std::string committed = doc.substr(start, end - start);
  const std::string generated = registry_markdown_table();
  if (committed == generated) return;
  if (const char* update = std::getenv("TAIFUN_UPDATE_DOCS");
      update && std::string(update) == "1") {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary);
      out << doc.substr(0, start) << generated << doc.substr(end);
      ASSERT_TRUE(out.flush()) << "cannot write " << tmp;
    }
    ASSERT_EQ(std::rename(tmp.c_str(), path.c_str()), 0) << "cannot replace " << path;
    GTEST_SKIP() << "regenerated the identifier table of " << path;
  }
  std::istringstream a(committed), g(generated);
  std::string la, lg;
  int line = 0;
  while (true) {
    const bool ha = static_cast<bool>(std::getline(a, la)),
               hg = static_cast<bool>(std::getline(g, lg));
    ++line;
    if (!ha && !hg) break;
    if (!ha || !hg || la != lg) {
      ADD_FAILURE() << "docs/input.md is out of date with the registry at line " << line
                    << " of the generated table:\n  committed: " << (ha ? la : "<end>")
                    << "\n  generated: " << (hg ? lg : "<end>")
                    << "\nregenerate: TAIFUN_UPDATE_DOCS=1 build/taifun_tests "
                       "--gtest_filter=InputDocs.GeneratedTableIsCurrent";
      break;
    }
  }
  FAIL() << "docs/input.md's identifier table differs from registry_markdown_table()";
}

}  // namespace
