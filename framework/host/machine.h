// A description of the machine a run or a report was made on, for provenance: CPU model,
// logical cores and operating system (no host name or user).
#ifndef SRL_HOST_MACHINE_H_
#define SRL_HOST_MACHINE_H_

#include <nlohmann/json.hpp>

namespace srl::host {

nlohmann::ordered_json MachineDescription();

}  // namespace srl::host

#endif  // SRL_HOST_MACHINE_H_
