// libFuzzer target for the checkpoint reader: a state.bin is unsealed (magic, length,
// checksum) and its payload read field by field as a resume reads it (counters, vectors of
// floats and doubles, strings, nested JSON). A malformed file must end in an
// srl::host::Error, never in a crash, an overread or an unbounded allocation.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "framework/host/checkpoint.h"
#include "framework/host/error.h"

using srl::host::Error;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  // the sealed form, and the bytes as a payload directly (the checksum would stop most
  // mutations before the field reader)
  for (const bool sealed : {true, false}) {
    try {
      srl::host::ByteReader r(sealed ? srl::host::UnsealCheckpoint(bytes, "fuzz/state.bin") : bytes);
      for (int i = 0; i < 3; ++i) r.Get<int64_t>();
      r.Get<double>();
      r.GetVector<float>();
      r.GetVector<double>();
      static_cast<void>(nlohmann::json::parse(r.GetString(), nullptr, /*allow_exceptions=*/false));
      r.GetVector<uint64_t>();
      while (!r.at_end()) r.GetString();
    } catch (const Error&) {
    }
  }
  return 0;
}
