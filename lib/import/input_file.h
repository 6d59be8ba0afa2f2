// The checks every importer makes before handing a path to its parser, so that a missing or
// unreadable asset gets the same one-line message whatever its format.
#pragma once

#include <string>

namespace skinbake {

// Throws InputError "PATH: no such file" / "is a directory" / "cannot be opened for reading".
void require_readable_file(const std::string& path);

}  // namespace skinbake
