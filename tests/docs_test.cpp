// Every C++ snippet in docs/ must come from a file under examples/, which ctest builds
// and runs, and every Python snippet from the plotting script: documentation code that
// is not tested is a bug.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.hpp"

namespace skein {
namespace {

// Checks every ```<language> block in docs/*.md against `source`; returns how many.
int expect_snippets_quoted(const std::string& language, const std::string& source,
                           const std::string& source_name) {
  const std::string fence = "```" + language + "\n";
  int snippets = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::source_path("docs"))) {
    if (entry.path().extension() != ".md") continue;
    const std::string text = testing::read_text(entry.path());
    std::size_t at = 0;
    while ((at = text.find(fence, at)) != std::string::npos) {
      const std::size_t begin = at + fence.size();
      const std::size_t end = text.find("```", begin);
      if (end == std::string::npos) {
        ADD_FAILURE() << entry.path() << ": unclosed code block";
        break;
      }
      const std::string snippet = text.substr(begin, end - begin);
      EXPECT_NE(source.find(snippet), std::string::npos)
          << entry.path().filename() << " quotes " << language << " that is not in " << source_name
          << ":\n"
          << snippet;
      ++snippets;
      at = end + 3;
    }
  }
  return snippets;
}

TEST(Docs, EveryCppSnippetIsQuotedFromATestedExample) {
  std::string examples;
  for (const auto& entry : std::filesystem::directory_iterator(testing::source_path("examples"))) {
    if (entry.path().extension() == ".cpp") examples += testing::read_text(entry.path());
  }
  EXPECT_GT(expect_snippets_quoted("cpp", examples, "any example"), 0);
}

// The Python in docs/ is quoted from the plotting script, whose every figure the plot
// tests draw.
TEST(Docs, EveryPythonSnippetIsQuotedFromThePlottingScript) {
  const std::string script = testing::read_text(testing::source_path("cli/skein_plot.py"));
  EXPECT_GT(expect_snippets_quoted("python", script, "cli/skein_plot.py"), 0);
}

}  // namespace
}  // namespace skein
