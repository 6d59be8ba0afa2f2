// SIGINT and SIGTERM as a request to stop: the handler only records the signal, and the frame
// loops (render, bake) check it after each frame, so that a farm's kill or a Ctrl-C stops cleanly:
// temporaries removed, what is complete kept and described, exit 128 + signal (130, 143).
#pragma once

#include "core/error.h"

namespace skinbake {

// Installs the handlers (the CLI calls it once, before any work).
void install_stop_handlers();

// The signal that asked to stop, or 0.
int stop_requested();

// Thrown by a frame loop that stopped on request; its exit code is 128 + the signal.
class Interrupted : public Error {
 public:
  explicit Interrupted(int signal);
};

}  // namespace skinbake
