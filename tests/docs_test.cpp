// Every C++ snippet in README.md and docs/*.md must come from a file under examples/,
// which ctest builds and runs, and every Python snippet from the plotting script:
// documentation code that is not tested is a bug. A snippet is a run of whole,
// consecutive lines of one such file, quoted in full: not a shortened line, not lines
// picked out of order, not a block that runs across two files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "framework_support.hpp"

namespace skein {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
    begin = end + 1;
  }
  return lines;
}

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// A fenced code block of a Markdown file (``` or ~~~, indented by up to three spaces).
struct CodeBlock {
  std::string language;  // the info string's first word, lower case ("" if none)
  int line = 0;          // of the opening fence, from 1
  std::vector<std::string> lines;
};

// The fenced blocks of `text`; an unclosed one is reported in `problems`.
std::vector<CodeBlock> code_blocks(const std::string& text, const std::string& file,
                                   std::vector<std::string>& problems) {
  std::vector<CodeBlock> blocks;
  const auto lines = lines_of(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& opening = lines[i];
    const std::size_t indent = opening.find_first_not_of(' ');
    if (indent == std::string::npos || indent > 3) continue;
    const char mark = opening[indent];
    if (mark != '`' && mark != '~') continue;
    const std::size_t run = opening.find_first_not_of(mark, indent) == std::string::npos
                                ? opening.size() - indent
                                : opening.find_first_not_of(mark, indent) - indent;
    if (run < 3) continue;
    const std::string fence(run, mark);
    std::string info = opening.substr(indent + run);
    info.erase(0, info.find_first_not_of(" \t"));
    CodeBlock block;
    block.language = lowercase(info.substr(0, info.find_first_of(" \t{")));
    block.line = static_cast<int>(i) + 1;
    bool closed = false;
    for (++i; i < lines.size(); ++i) {
      const std::string& line = lines[i];
      const std::size_t at = line.find_first_not_of(' ');
      if (at != std::string::npos && at <= 3 && line.compare(at, run, fence) == 0 &&
          line.find_first_not_of(std::string(1, mark) + " \t", at) == std::string::npos) {
        closed = true;
        break;
      }
      // Content is indented like its fence (a block inside a list item).
      std::size_t strip = 0;
      while (strip < indent && strip < line.size() && line[strip] == ' ') ++strip;
      block.lines.push_back(line.substr(strip));
    }
    if (!closed) {
      problems.push_back(file + ":" + std::to_string(block.line) + ": unclosed code block");
      break;
    }
    blocks.push_back(std::move(block));
  }
  return blocks;
}

// Whether `block` is lines [k, k + block.size()) of `source` for some k.
bool quoted_in_full(const std::vector<std::string>& block, const std::vector<std::string>& source) {
  if (block.empty() || block.size() > source.size()) return false;
  return std::search(source.begin(), source.end(), block.begin(), block.end()) != source.end();
}

struct Sources {
  std::set<std::string> languages;           // lower case, as in the fence
  std::map<std::string, std::string> files;  // name -> text
};

// Checks every block in `languages` of every document against `sources`; returns the
// problems (empty when all is well) and counts the blocks checked.
std::vector<std::string> check_snippets(const std::map<std::string, std::string>& documents,
                                        const Sources& sources, int& checked) {
  std::vector<std::string> problems;
  std::map<std::string, std::vector<std::string>> source_lines;
  for (const auto& [name, text] : sources.files) source_lines[name] = lines_of(text);
  for (const auto& [document, text] : documents) {
    for (const CodeBlock& block : code_blocks(text, document, problems)) {
      if (!sources.languages.contains(block.language)) continue;
      ++checked;
      const bool found = std::any_of(source_lines.begin(), source_lines.end(), [&](const auto& s) {
        return quoted_in_full(block.lines, s.second);
      });
      if (found) continue;
      std::string names;
      for (const auto& entry : sources.files) names += (names.empty() ? "" : ", ") + entry.first;
      std::string quoted;
      for (const auto& line : block.lines) quoted += line + "\n";
      problems.push_back(document + ":" + std::to_string(block.line) + ": a ```" + block.language +
                         " block that is not whole consecutive lines of one of " + names + ":\n" +
                         quoted);
    }
  }
  return problems;
}

// README.md and docs/*.md.
std::map<std::string, std::string> documents() {
  std::map<std::string, std::string> out;
  out["README.md"] = testing::read_text(testing::source_path("README.md"));
  for (const auto& entry : std::filesystem::directory_iterator(testing::source_path("docs"))) {
    if (entry.path().extension() != ".md") continue;
    out["docs/" + entry.path().filename().string()] = testing::read_text(entry.path());
  }
  return out;
}

const std::set<std::string> kCpp = {"cpp", "c++", "cxx", "cc"};
const std::set<std::string> kPython = {"python", "py"};

// Every C++ source and header under examples/, its subdirectories too: the programs
// ctest builds and runs, and the plugin project examples/plugin-unicycle/, which ctest
// builds against an installed tree and runs through the installed tool
// (install.plugin_unicycle).
Sources examples() {
  Sources sources{kCpp, {}};
  const std::filesystem::path root = testing::source_path("examples");
  for (auto it = std::filesystem::recursive_directory_iterator(root);
       it != std::filesystem::recursive_directory_iterator(); ++it) {
    // A build directory made inside the plugin project holds generated code, no example.
    if (it->is_directory() && it->path().filename().string().starts_with("build")) {
      it.disable_recursion_pending();
      continue;
    }
    const auto extension = it->path().extension();
    if (!it->is_regular_file() || (extension != ".cpp" && extension != ".hpp")) continue;
    sources.files["examples/" + it->path().lexically_relative(root).generic_string()] =
        testing::read_text(it->path());
  }
  return sources;
}

TEST(Docs, EveryCppSnippetIsQuotedInFullFromATestedExample) {
  int checked = 0;
  for (const auto& problem : check_snippets(documents(), examples(), checked)) {
    ADD_FAILURE() << problem;
  }
  EXPECT_GE(checked, 15);  // docs/guide.md quotes four programs and eleven plugin excerpts
}

// The plugin project's sources are among the files a snippet may come from; its build
// directories are not.
TEST(Docs, SnippetSourcesIncludeThePluginProjectUnderExamples) {
  const Sources sources = examples();
  EXPECT_TRUE(sources.files.contains("examples/minimise_function.cpp"));
  EXPECT_TRUE(sources.files.contains("examples/plugin-unicycle/unicycle.hpp"));
  EXPECT_TRUE(sources.files.contains("examples/plugin-unicycle/coordinate_search.cpp"));
  for (const auto& [name, text] : sources.files) {
    EXPECT_EQ(name.find("/build"), std::string::npos) << name;
  }
}

// The Python in the docs is quoted from the plotting script, whose every figure the plot
// tests draw.
TEST(Docs, EveryPythonSnippetIsQuotedInFullFromThePlottingScript) {
  const Sources script{
      kPython,
      {{"cli/skein_plot.py", testing::read_text(testing::source_path("cli/skein_plot.py"))}}};
  int checked = 0;
  for (const auto& problem : check_snippets(documents(), script, checked)) ADD_FAILURE() << problem;
  EXPECT_GE(checked, 1);
}

// The check itself, on made-up documents: what it must refuse.
TEST(Docs, TheSnippetCheckRefusesWhatIsNotQuotedInFull) {
  const Sources sources{
      kCpp,
      {{"a.cpp", "int main() {\n  int x = 1;\n  int y = 2;\n  return x + y;\n}\n"},
       {"b.cpp", "void f() {}\nvoid g() {}\n"}}};
  const auto problems_in = [&](const std::string& markdown) {
    int checked = 0;
    auto problems = check_snippets({{"doc.md", markdown}}, sources, checked);
    return std::make_pair(checked, problems.size());
  };
  using Result = std::pair<int, std::size_t>;
  // Whole consecutive lines, under every spelling of the fence: accepted.
  EXPECT_EQ(problems_in("```cpp\n  int x = 1;\n  int y = 2;\n```\n"), Result(1, 0));
  EXPECT_EQ(problems_in("```c++\nvoid g() {}\n```\n"), Result(1, 0));
  EXPECT_EQ(problems_in("```C++\nvoid f() {}\n```\n~~~CPP\nvoid f() {}\n~~~\n"), Result(2, 0));
  EXPECT_EQ(problems_in("- item:\n\n  ```cpp\n  void f() {}\n  ```\n"), Result(1, 0));
  // A line cut short, a line left out, lines out of order, a block across two files,
  // an empty block, code in no file: refused, whatever the fence's spelling.
  EXPECT_EQ(problems_in("```cpp\n  int x = 1;\n  int y\n```\n"), Result(1, 1));
  EXPECT_EQ(problems_in("```cpp\n  int x = 1;\n  return x + y;\n```\n"), Result(1, 1));
  EXPECT_EQ(problems_in("```cpp\n  int y = 2;\n  int x = 1;\n```\n"), Result(1, 1));
  EXPECT_EQ(problems_in("```cpp\n}\nvoid f() {}\n```\n"), Result(1, 1));
  EXPECT_EQ(problems_in("```cpp\n```\n"), Result(1, 1));
  EXPECT_EQ(problems_in("```c++\nint z;\n```\n"), Result(1, 1));
  EXPECT_EQ(problems_in("```C++\nint z;\n```\n"), Result(1, 1));
  EXPECT_EQ(problems_in("````cpp title=\"x\"\nint z;\n````\n"), Result(1, 1));
  // Other languages are not C++; an unclosed block is a problem of its own.
  EXPECT_EQ(problems_in("```yaml\nint z;\n```\n"), Result(0, 0));
  EXPECT_EQ(problems_in("```cpp\nvoid f() {}\n"), Result(0, 1));
}

}  // namespace
}  // namespace skein
