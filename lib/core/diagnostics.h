// Collects the warnings an operation raises so that the caller decides where they go
// (the CLI prints them to stderr; `info` lists them in its report). Library code never prints.
#pragma once

#include <set>
#include <string>
#include <vector>

namespace skinbake {

struct Diagnostics {
  std::vector<std::string> warnings;  // in the order raised, each at most once

  // Adds a warning unless the same text was already recorded ("warn once").
  void warn(const std::string& message) {
    if (seen_.insert(message).second) warnings.push_back(message);
  }

 private:
  std::set<std::string> seen_;
};

}  // namespace skinbake
