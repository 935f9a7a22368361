// The files a MuJoCo model pulls in (mujoco_files.hpp).
#include "mujoco_files.hpp"

#include <algorithm>
#include <filesystem>
#include <set>
#include <vector>

#include "underact/core/error.hpp"
#include "underact/io/text_file.hpp"

namespace underact::io {

namespace {

namespace fs = std::filesystem;

constexpr int kMaxIncludes = 256;  // files in all; deeper or more is refused

struct Attribute {
  std::string tag, name, value;
  int line;
};

// The attributes of every element of an XML text (comments, declarations and text skipped);
// enough of XML for the names of files.
std::vector<Attribute> attributes(const std::string& text) {
  std::vector<Attribute> out;
  size_t i = 0;
  int line = 1;
  auto advance_to = [&](size_t j) {
    line += static_cast<int>(std::count(text.begin() + static_cast<long>(i),
                                        text.begin() + static_cast<long>(std::min(j, text.size())),
                                        '\n'));
    i = j;
  };
  while (true) {
    const size_t lt = text.find('<', i);
    if (lt == std::string::npos) break;
    advance_to(lt);
    if (text.compare(i, 4, "<!--") == 0) {
      const size_t end = text.find("-->", i);
      advance_to(end == std::string::npos ? text.size() : end + 3);
      continue;
    }
    if (i + 1 < text.size() && (text[i + 1] == '?' || text[i + 1] == '!' || text[i + 1] == '/')) {
      const size_t end = text.find('>', i);
      advance_to(end == std::string::npos ? text.size() : end + 1);
      continue;
    }
    size_t j = i + 1;
    while (j < text.size() && !isspace(static_cast<unsigned char>(text[j])) && text[j] != '>' &&
           text[j] != '/')
      ++j;
    const std::string tag = text.substr(i + 1, j - i - 1);
    advance_to(j);
    // name="value" pairs up to the end of the tag
    while (i < text.size() && text[i] != '>') {
      if (isspace(static_cast<unsigned char>(text[i])) || text[i] == '/') {
        advance_to(i + 1);
        continue;
      }
      size_t eq = i;
      while (eq < text.size() && text[eq] != '=' && text[eq] != '>' &&
             !isspace(static_cast<unsigned char>(text[eq])))
        ++eq;
      const std::string name = text.substr(i, eq - i);
      size_t q = eq;
      while (q < text.size() && (isspace(static_cast<unsigned char>(text[q])) || text[q] == '='))
        ++q;
      if (q >= text.size() || (text[q] != '"' && text[q] != '\'')) {
        advance_to(std::max(q, i + 1));
        continue;
      }
      const size_t close = text.find(text[q], q + 1);
      if (close == std::string::npos) {
        advance_to(text.size());
        break;
      }
      out.push_back({tag, name, text.substr(q + 1, close - q - 1), line});
      advance_to(close + 1);
    }
    if (i < text.size()) advance_to(i + 1);
  }
  return out;
}

struct Xml {
  fs::path path;
  std::vector<Attribute> attributes;
};

}  // namespace

void check_mujoco_files(const std::string& file) {
  const fs::path top = fs::path(file).parent_path();
  std::vector<Xml> xmls;
  std::set<fs::path> seen;
  // the top-level file and its includes, depth first, each read once: what is still to read,
  // with the file and line that include it (none for the top one)
  struct Pending {
    fs::path path, from;
    int line;
    std::string name;  // as the include wrote it
  };
  std::vector<Pending> todo{{fs::path(file), {}, 0, {}}};
  while (!todo.empty()) {
    const Pending p = todo.back();
    todo.pop_back();
    // the filesystem's calls without exceptions: a name too long or a component that is no
    // directory is a file that is not there (read_text_file then says so)
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(p.path, ec);
    if (!seen.insert(ec ? p.path : canonical).second) continue;
    if (static_cast<int>(seen.size()) > kMaxIncludes)
      throw Error("includes more than " + std::to_string(kMaxIncludes) + " files", "", file, 0);
    std::string text;
    try {  // read as every file the tool reads; an included one's error names the include's line
      text = read_text_file(p.path.string());
    } catch (const Error& e) {
      if (p.from.empty()) throw;
      throw Error("includes '" + p.name + "': " + e.description(), "", p.from.string(), p.line);
    }
    xmls.push_back({p.path, attributes(text)});
    for (const Attribute& a : xmls.back().attributes) {
      if (a.tag != "include" || a.name != "file") continue;
      for (const fs::path& c : {p.path.parent_path() / a.value, top / a.value}) {
        if (const char* what = not_regular_file(c.string()))
          throw Error("includes '" + a.value + "', which is " + what + ", not a regular file", "",
                      p.path.string(), a.line);
        if (std::error_code exists_ec; fs::exists(c, exists_ec)) {
          todo.push_back({c, p.path, a.line, a.value});
          break;
        }
      }
    }
  }
  // the asset folders the compiler names, anywhere
  std::vector<fs::path> dirs{top};
  for (const Xml& x : xmls)
    for (const Attribute& a : x.attributes)
      if (a.tag == "compiler" &&
          (a.name == "meshdir" || a.name == "texturedir" || a.name == "assetdir"))
        dirs.push_back(top / a.value);
  for (const Xml& x : xmls)
    for (const Attribute& a : x.attributes) {
      if (a.tag == "include" || a.name.rfind("file", 0) != 0) continue;
      std::vector<fs::path> candidates{x.path.parent_path() / a.value};
      for (const fs::path& d : dirs) candidates.push_back(d / a.value);
      for (const fs::path& c : candidates)
        if (const char* what = not_regular_file(c.string()))
          throw Error("<" + a.tag + " " + a.name + "=\"" + a.value + "\"> names " + what +
                          ", not a regular file",
                      "", x.path.string(), a.line);
    }
}

}  // namespace underact::io
