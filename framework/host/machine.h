// Provenance of a run or a report: the machine it was made on and the build of the host
// that made it (no host name or user).
#ifndef SRL_HOST_MACHINE_H_
#define SRL_HOST_MACHINE_H_

#include <nlohmann/json.hpp>

namespace srl::host {

// The CPU model, logical cores and operating system of this machine.
nlohmann::ordered_json MachineDescription();

// The host binary's build: the compiler and its version, the CPU it was compiled for
// ("native (<cpu>)" when SRL_NATIVE built it for the building machine's CPU, "generic"
// otherwise) and the vector extensions it uses. Two builds that differ here can round
// differently, so a run's bits are reproduced only under the same build
// (docs/architecture.md, "Determinism").
nlohmann::ordered_json BuildDescription();

}  // namespace srl::host

#endif  // SRL_HOST_MACHINE_H_
