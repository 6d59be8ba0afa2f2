// Text bound for the terminal: messages can quote bytes from the user's files (a parse error
// shows the JSON it choked on), so control characters and invalid UTF-8 are escaped as \xNN and
// the result is always valid UTF-8 on one line.
#pragma once

#include <string>
#include <string_view>

namespace skinbake::cli {

std::string printable(std::string_view text);

}  // namespace skinbake::cli
