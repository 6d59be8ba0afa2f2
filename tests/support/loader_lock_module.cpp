// A module whose constructor holds the dynamic loader's lock for as long as a test wants: it
// writes a byte to the file descriptor SKINBAKE_LOADER_LOCK_ENTERED_FD names, then waits for one
// on SKINBAKE_LOADER_LOCK_RELEASE_FD. The dlopen() that runs it holds the lock meanwhile, as the
// image codec's 0.3-0.5 s load does during a render's set-up (skin_fast_skinner_test.cpp).
#include <unistd.h>

#include <cstdlib>

namespace {

int fd_from(const char* name) {
  const char* value = std::getenv(name);
  return value ? std::atoi(value) : -1;
}

__attribute__((constructor)) void hold_the_loader() {
  const int entered = fd_from("SKINBAKE_LOADER_LOCK_ENTERED_FD");
  const int release = fd_from("SKINBAKE_LOADER_LOCK_RELEASE_FD");
  if (entered < 0 || release < 0) return;
  char byte = 1;
  if (write(entered, &byte, 1) != 1) return;
  while (read(release, &byte, 1) < 0) {
  }
}

}  // namespace
