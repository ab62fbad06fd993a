#include "machine.h"

#include <sys/utsname.h>

#include <fstream>
#include <string>
#include <thread>
#include <vector>

#ifndef SRL_BUILD_TARGET
#define SRL_BUILD_TARGET "unknown"
#endif

namespace srl::host {

nlohmann::ordered_json MachineDescription() {
  std::string cpu = "unknown";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(line.find_first_not_of(' ', colon + 1));
      break;
    }
  }
  utsname u{};
  const std::string os = ::uname(&u) == 0 ? std::string(u.sysname) + " " + u.release + " " + u.machine : "unknown";
  return {{"cpu", cpu}, {"logical_cores", std::thread::hardware_concurrency()}, {"os", os}};
}

nlohmann::ordered_json BuildDescription() {
#if defined(__clang__)
  const std::string compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
  const std::string compiler = "GCC " __VERSION__;
#else
  const std::string compiler = "unknown";
#endif
  std::vector<std::string> extensions;
#ifdef __SSE4_2__
  extensions.push_back("sse4.2");
#endif
#ifdef __AVX__
  extensions.push_back("avx");
#endif
#ifdef __AVX2__
  extensions.push_back("avx2");
#endif
#ifdef __FMA__
  extensions.push_back("fma");
#endif
#ifdef __AVX512F__
  extensions.push_back("avx512f");
#endif
#ifdef __AVX512VL__
  extensions.push_back("avx512vl");
#endif
#ifdef __ARM_NEON
  extensions.push_back("neon");
#endif
  return {{"compiler", compiler}, {"target", SRL_BUILD_TARGET}, {"vector_extensions", extensions}};
}

}  // namespace srl::host
