#include "machine.h"

#include <sys/utsname.h>

#include <fstream>
#include <string>
#include <thread>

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

}  // namespace srl::host
