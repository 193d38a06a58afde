// Every C++ snippet in docs/ must come from a file under examples/, which ctest builds
// and runs, and every Python snippet from the plotting script: documentation code that
// is not tested is a bug.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_support.hpp"

namespace skein {
namespace {

TEST(Docs, EveryCppSnippetIsQuotedFromATestedExample) {
  std::string examples;
  for (const auto& entry : std::filesystem::directory_iterator(testing::source_path("examples"))) {
    if (entry.path().extension() == ".cpp") examples += testing::read_text(entry.path());
  }
  int snippets = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::source_path("docs"))) {
    if (entry.path().extension() != ".md") continue;
    const std::string text = testing::read_text(entry.path());
    std::size_t at = 0;
    while ((at = text.find("```cpp\n", at)) != std::string::npos) {
      const std::size_t begin = at + 7;
      const std::size_t end = text.find("```", begin);
      ASSERT_NE(end, std::string::npos) << entry.path() << ": unclosed code block";
      const std::string snippet = text.substr(begin, end - begin);
      EXPECT_NE(examples.find(snippet), std::string::npos)
          << entry.path().filename() << " quotes code that is in no example:\n"
          << snippet;
      ++snippets;
      at = end + 3;
    }
  }
  EXPECT_GT(snippets, 0);
}

// The Python in docs/ is quoted from the plotting script, whose every figure the plot
// tests draw.
TEST(Docs, EveryPythonSnippetIsQuotedFromThePlottingScript) {
  const std::string script = testing::read_text(testing::source_path("cli/skein_plot.py"));
  int snippets = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::source_path("docs"))) {
    if (entry.path().extension() != ".md") continue;
    const std::string text = testing::read_text(entry.path());
    std::size_t at = 0;
    while ((at = text.find("```python\n", at)) != std::string::npos) {
      const std::size_t begin = at + 10;
      const std::size_t end = text.find("```", begin);
      ASSERT_NE(end, std::string::npos) << entry.path() << ": unclosed code block";
      const std::string snippet = text.substr(begin, end - begin);
      EXPECT_NE(script.find(snippet), std::string::npos)
          << entry.path().filename() << " quotes Python that is not in cli/skein_plot.py:\n"
          << snippet;
      ++snippets;
      at = end + 3;
    }
  }
  EXPECT_GT(snippets, 0);
}

}  // namespace
}  // namespace skein
