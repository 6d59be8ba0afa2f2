// Reproduces what stopped LeakSanitizer at the exit of render processes ("Tracer caught signal
// 11 ... LeakSanitizer has encountered a fatal error"): threads alive at exit that hold dynamic
// TLS of a dlopen()ed library, as llvmpipe's threads hold Mesa's. GCC 12's sanitizer runtime
// (and LLVM's up to 16) takes a heap-allocated TLS block that starts 16 bytes into a page for a
// glibc 2.19-2.24 block header, reads its start and size from the two words before it, and the
// leak check's tracer faults scanning that range. ASAN_OPTIONS=intercept_tls_get_addr=0 (set by
// scripts/test.sh --sanitize) turns the interceptor off. tests/sanitizer/dynamic_tls_test.sh runs
// this both ways.
#include <dlfcn.h>
#include <pthread.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace {

void (*touch_tls)() = nullptr;
pthread_barrier_t touched;

void* worker(void*) {
  touch_tls();
  pthread_barrier_wait(&touched);
  pause();  // alive at exit, so the leak check scans this thread's TLS
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: dynamic_tls_leak_check MODULE.so\n");
    return 2;
  }
  void* module = dlopen(argv[1], RTLD_NOW);
  if (!module) {
    std::fprintf(stderr, "%s\n", dlerror());
    return 2;
  }
  touch_tls = reinterpret_cast<void (*)()>(dlsym(module, "touch_tls"));
  constexpr int kThreads = 300;  // llvmpipe starts a few per context; more make the bug certain
  pthread_barrier_init(&touched, nullptr, kThreads + 1);
  for (int i = 0; i < kThreads; ++i) {
    pthread_t thread;
    pthread_create(&thread, nullptr, worker, nullptr);
  }
  pthread_barrier_wait(&touched);
  std::exit(0);  // LeakSanitizer runs here
}
