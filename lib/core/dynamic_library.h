// A dlopen()ed shared library: the GL implementations (two never mix) and the image codec module
// (image/image_codec.h). RTLD_LOCAL keeps its symbols out of the global namespace. It is never
// dlclose()d: GL drivers leave threads and atexit handlers behind and do not support being
// unloaded, and leak checkers need the module mapped to name what it holds at exit.
#pragma once

#include <cstdlib>
#include <stdexcept>
#include <string>

#include <dlfcn.h>

namespace skinbake {

class DynamicLibrary {
 public:
  // Opens `name`, or the path in environment variable `override_env` when it is set.
  DynamicLibrary(const std::string& name, const char* override_env) {
    const char* env = override_env ? std::getenv(override_env) : nullptr;
    path_ = env && *env ? env : name;
    handle_ = dlopen(path_.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle_) {
      const char* why = dlerror();
      throw std::runtime_error("cannot load " + path_ +
                               (why ? std::string(": ") + why : std::string()));
    }
  }
  ~DynamicLibrary() = default;
  DynamicLibrary(const DynamicLibrary&) = delete;
  DynamicLibrary& operator=(const DynamicLibrary&) = delete;

  // The symbol `name` cast to function type F; throws when it is missing.
  template <typename F>
  F symbol(const char* name) const {
    void* p = dlsym(handle_, name);
    if (!p) throw std::runtime_error(path_ + " has no " + name);
    return reinterpret_cast<F>(p);
  }

 private:
  std::string path_;
  void* handle_ = nullptr;
};

}  // namespace skinbake
