// Reads an enumeration a plugin filled in as the integer it holds: a C plugin can put any
// value there, and loading a value outside the enumeration's range as the enum type is
// undefined behaviour in C++. The host checks the integer before it trusts the field.
#ifndef SRL_HOST_ABI_ENUM_H_
#define SRL_HOST_ABI_ENUM_H_

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace srl::host {

// The bits of `field` as an unsigned integer of its size.
template <typename Enum>
uint32_t RawEnumValue(const Enum& field) {
  static_assert(std::is_enum_v<Enum> && sizeof(Enum) == sizeof(uint32_t));
  uint32_t value;
  std::memcpy(&value, &field, sizeof(value));
  return value;
}

}  // namespace srl::host

#endif  // SRL_HOST_ABI_ENUM_H_
