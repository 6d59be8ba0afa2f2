// README's usage block against the binary's --help: every option the README lists for a
// subcommand is in that subcommand's --help, and the reverse, so the two cannot drift apart.
// Also: every --help ends with example command lines.
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

using Options = std::set<std::string>;

Options options_in(const std::string& text) {
  Options found;
  static const std::regex option("--[a-z][a-z-]*[a-z]");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), option);
       it != std::sregex_iterator(); ++it)
    found.insert(it->str());
  return found;
}

// README's "## Usage" code block, as entries: "info", "render", ... and "--check" (the line that
// describes --check's own options), each with its text.
std::map<std::string, std::string> readme_usage() {
  const std::string readme = test::read_file(test::source_dir() / "README.md");
  const size_t usage = readme.find("\n## Usage");
  const size_t open = readme.find("```\n", usage), close = readme.find("```", open + 4);
  std::istringstream block(readme.substr(open + 4, close - open - 4));
  std::map<std::string, std::string> entries;
  std::string current;
  for (std::string line; std::getline(block, line);) {
    if (line.rfind("skinbake ", 0) == 0) {
      current = line.substr(9, line.find(' ', 9) - 9);
    } else if (line.rfind("--check", 0) == 0) {
      current = "--check";
    } else if (line.empty() || line[0] != ' ') {
      current.clear();
      continue;
    }
    if (!current.empty()) entries[current] += line + "\n";
  }
  return entries;
}

TEST(CliHelp, ReadmeUsageAndHelpListTheSameOptions) {
  const auto entries = readme_usage();
  for (const char* name : {"info", "render", "weights", "diff", "bake", "--check"})
    ASSERT_TRUE(entries.count(name)) << "README usage has no entry for " << name;
  auto readme_options = [&](const std::string& sub) {
    const std::string& text = entries.at(sub);
    Options options = options_in(text);
    if (text.find("the render options") != std::string::npos) {
      Options render = options_in(entries.at("render"));
      for (const char* only : {"--weights-pass", "--weights-mode"}) render.erase(only);
      options.insert(render.begin(), render.end());
    }
    if (options.count("--check")) {
      const Options check = options_in(entries.at("--check"));
      options.insert(check.begin(), check.end());
    }
    if (options.count("--check") || text.find("the diff options") != std::string::npos) {
      const Options diff = options_in(entries.at("diff"));
      options.insert(diff.begin(), diff.end());
    }
    return options;
  };
  for (const char* sub : {"info", "render", "weights", "diff", "bake"}) {
    SCOPED_TRACE(sub);
    const auto help = test::run_skinbake({sub, "--help"});
    ASSERT_EQ(help.exit_code, 0);
    Options in_help = options_in(help.out);
    in_help.erase("--help");
    const Options in_readme = readme_options(sub);
    for (const std::string& o : in_readme)
      EXPECT_TRUE(in_help.count(o))
          << "README lists " << o << " for " << sub << "; --help does not";
    for (const std::string& o : in_help)
      EXPECT_TRUE(in_readme.count(o)) << sub << " --help has " << o << "; README's usage does not";
    // Two or three real example command lines close every --help.
    const size_t examples = help.out.find("Examples:\n");
    ASSERT_NE(examples, std::string::npos) << help.out;
    int lines = 0;
    std::istringstream tail(help.out.substr(examples));
    for (std::string line; std::getline(tail, line);)
      lines += line.rfind(std::string("  skinbake ") + sub + " ", 0) == 0;
    EXPECT_GE(lines, 2);
    EXPECT_LE(lines, 3);
  }
}

TEST(CliHelp, TheFirstExampleOfEachHelpRuns) {
  // The examples that name the bundled example asset run as written (from the repository root).
  test::TempDir dir;
  for (const char* sub : {"info", "render", "weights", "bake"}) {
    SCOPED_TRACE(sub);
    const std::string help = test::run_skinbake({sub, "--help"}).out;
    std::istringstream in(help.substr(help.find("Examples:\n")));
    std::string line;
    std::getline(in, line);
    std::getline(in, line);
    std::istringstream words(line);
    std::vector<std::string> args;
    for (std::string w; words >> w;) {
      if (w == "skinbake") continue;
      if (w.rfind("examples/", 0) == 0) w = (test::source_dir() / w).string();
      if (w.rfind("out/", 0) == 0) w = (dir / w.substr(4)).string();
      args.push_back(w);
    }
    if (std::string(sub) != "info") args.insert(args.end(), {"--frames", "0-1", "--quiet"});
    const auto r = test::run_skinbake(args);
    EXPECT_EQ(r.exit_code, 0) << line << "\n" << r.err;
  }
}

}  // namespace
}  // namespace skinbake
