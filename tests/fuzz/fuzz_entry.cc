// libFuzzer's entry point for every target of tests/fuzz (linked by
// ptisim_add_fuzz_target): the input goes to the target's FuzzOneInput.

#include <cxxabi.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <string_view>
#include <typeinfo>

#include "slam/core/error.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

// "YAML::TypedBadConversion<std::string>" rather than its mangled name.
std::string TypeName(const std::type_info& type) {
  int status = 0;
  std::unique_ptr<char, decltype(&std::free)> name(
      abi::__cxa_demangle(type.name(), nullptr, nullptr, &status), &std::free);
  return status == 0 && name ? name.get() : type.name();
}

// A parser let an exception other than InputError escape: the callers
// (the ptisim tool) only turn InputError into a message naming the input.
// Aborting makes libFuzzer save the input as a crash.
[[noreturn]] void Finding(const std::string& type, const char* what) {
  std::fprintf(stderr, "==fuzz== FINDING: uncaught %s: %s\n", type.c_str(), what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    ptisim::fuzz::FuzzOneInput(
        std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const ptisim::slam::InputError&) {
    // The promised answer to bad input.
  } catch (const std::exception& e) {
    Finding(TypeName(typeid(e)), e.what());
  } catch (...) {
    const std::type_info* type = abi::__cxa_current_exception_type();
    Finding(type ? TypeName(*type) : "exception", "(not a std::exception)");
  }
  return 0;
}
