#include "runtime/core/blas.h"

#include <dlfcn.h>
#include <link.h>

#include <filesystem>
#include <string_view>

namespace srl::runtime {
namespace {

int FindBlas(struct dl_phdr_info* info, size_t, void* data) {
  const std::string_view name = info->dlpi_name == nullptr ? "" : info->dlpi_name;
  const auto slash = name.rfind('/');
  const std::string_view base = slash == std::string_view::npos ? name : name.substr(slash + 1);
  if (base.starts_with("libblas.so") || base.starts_with("libopenblas")) {
    *static_cast<std::string*>(data) = std::string(name);
    return 1;
  }
  return 0;
}

// Before main, so no product runs with more threads than one.
[[gnu::constructor]] void OneThreadAtStartUp() { UseOneBlasThread(); }

}  // namespace

// Named by srl_core's link options (--undefined), so every program that links srl_core links
// this file, and with it the start-up rule above.
extern "C" const int srl_blas_one_thread_anchor = 1;

std::string LoadedBlas() {
  std::string path;
  dl_iterate_phdr(FindBlas, &path);
  if (path.empty()) return "none loaded";
  std::error_code error;
  const std::filesystem::path real = std::filesystem::canonical(path, error);
  std::string out = error ? path : real.string();
  using ConfigFn = char* (*)();
  if (auto config = reinterpret_cast<ConfigFn>(dlsym(RTLD_DEFAULT, "openblas_get_config"))) {
    out += std::string(" (") + config() + ")";
  }
  return out;
}

void UseOneBlasThread() {
  using SetThreadsFn = void (*)(int);
  if (auto set = reinterpret_cast<SetThreadsFn>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
    set(1);
  }
}

}  // namespace srl::runtime
