// A shared library with thread-local storage. Loaded with dlopen, its TLS is allocated per thread
// by glibc's __tls_get_addr from the heap, as Mesa's drivers' is (dynamic_tls_leak_check.cpp).
thread_local long counter[2];

extern "C" void touch_tls() {
  ++counter[0];
}
