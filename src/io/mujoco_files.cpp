// The files a MuJoCo model pulls in (mujoco_files.hpp).
#include "mujoco_files.hpp"

#include <sys/stat.h>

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

// What a path that exists but is not a regular file is, or nullptr.
const char* not_regular(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return nullptr;
  if (S_ISDIR(st.st_mode)) return "a directory";
  if (S_ISFIFO(st.st_mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "not a regular file";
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
  // the top-level file and its includes, depth first
  std::vector<fs::path> todo{fs::path(file)};
  while (!todo.empty()) {
    const fs::path p = todo.back();
    todo.pop_back();
    if (!seen.insert(fs::weakly_canonical(p)).second) continue;
    if (static_cast<int>(seen.size()) > kMaxIncludes)
      throw Error("includes more than " + std::to_string(kMaxIncludes) + " files", "", file, 0);
    xmls.push_back({p, attributes(read_text_file(p.string()))});
    for (const Attribute& a : xmls.back().attributes) {
      if (a.tag != "include" || a.name != "file") continue;
      if (a.value.find('\0') != std::string::npos)
        throw Error("includes a file name with a NUL byte", "", p.string(), a.line);
      for (const fs::path& c : {p.parent_path() / a.value, top / a.value}) {
        if (const char* what = not_regular(c))
          throw Error("includes '" + a.value + "', which is " + what + ", not a regular file", "",
                      p.string(), a.line);
        if (fs::exists(c)) {
          // read as every file the tool reads: the error names the include's line
          try {
            read_text_file(c.string());
          } catch (const Error& e) {
            throw Error("includes '" + a.value + "': " + e.description(), "", p.string(), a.line);
          }
          todo.push_back(c);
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
        if (const char* what = not_regular(c))
          throw Error("<" + a.tag + " " + a.name + "=\"" + a.value + "\"> names " + what +
                          ", not a regular file",
                      "", x.path.string(), a.line);
    }
}

}  // namespace underact::io
