/* srl_plugin.h: the one entry point every safe-rl-bench plugin exports, and the
 * versioned descriptor it returns. Plain C, stable across compilers. ABI version 1.5
 * (every minor version appended fields; docs/abi.md keeps the history). */
#ifndef SRL_ABI_SRL_PLUGIN_H_
#define SRL_ABI_SRL_PLUGIN_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The host refuses a plugin whose major differs or whose minor is newer than these. */
#define SRL_ABI_VERSION_MAJOR 1
#define SRL_ABI_VERSION_MINOR 6

/* Name of the symbol the host looks up in every plugin library. */
#define SRL_ENTRY_SYMBOL "srl_get_plugin_info"

#if defined(_WIN32)
#define SRL_EXPORT __declspec(dllexport)
#else
#define SRL_EXPORT __attribute__((visibility("default")))
#endif

/* Result of every call across the boundary; nothing throws. */
typedef enum srl_status {
  SRL_OK = 0,
  SRL_ERR_INVALID_ARGUMENT = 1, /* bad config value, wrong action size, unknown name */
  SRL_ERR_NUMERIC = 2,          /* NaN or Inf produced or received */
  SRL_ERR_BUFFER_TOO_SMALL = 3, /* caller's buffer too small; required size reported */
  SRL_ERR_STATE = 4,            /* call not valid now (e.g. step before reset) */
  SRL_ERR_INTERNAL = 5          /* anything else; the message says what */
} srl_status;

/* Caller-owned buffer for a NUL-terminated error message. The callee writes at most
 * `capacity` bytes including the NUL; `data` may be NULL when `capacity` is 0. */
typedef struct srl_error {
  char* data;
  size_t capacity;
} srl_error;

/* Caller-owned byte or text buffer the callee fills. On SRL_ERR_BUFFER_TOO_SMALL the
 * callee sets `size` to the bytes it needs and the caller retries. */
typedef struct srl_buffer {
  char* data;
  size_t capacity;
  size_t size; /* out: bytes written (text: excluding the NUL) */
} srl_buffer;

typedef enum srl_plugin_kind {
  SRL_KIND_ENVIRONMENT = 1, /* `api` points to an srl_env_api */
  SRL_KIND_ALGORITHM = 2    /* `api` points to an srl_algo_api */
} srl_plugin_kind;

/* One thing a plugin can create: an environment of a family, or an algorithm.
 * `config_schema` is a JSON object mapping each key to
 * {"type": "number"|"integer"|"boolean"|"string"|"integer_array", "default": v,
 *  "min": x, "max": y, "choices": [...], "nullable": true, "doc": "one line"};
 * "min", "max" (bounds of a number, or of each element), "choices" and "nullable"
 * (null allowed) are optional; the default must satisfy the spec. Integers are checked
 * exactly (an integral number beyond 2^53 is refused), and an integer key without "max"
 * must fit an int (at most 2147483647).
 * The host validates a user's configuration against it and passes the plugin a
 * complete configuration (every key present) as a JSON object. */
typedef struct srl_component {
  const char* name;
  const char* description;
  const char* config_schema;
} srl_component;

/* The descriptor. Static storage in the plugin; valid while the library is loaded. */
typedef struct srl_plugin_info {
  uint32_t abi_major;   /* SRL_ABI_VERSION_MAJOR the plugin was built against */
  uint32_t abi_minor;   /* SRL_ABI_VERSION_MINOR the plugin was built against */
  uint32_t struct_size; /* sizeof(srl_plugin_info) as the plugin saw it */
  srl_plugin_kind kind;
  const char* name;        /* library name, e.g. "classic" or "ppo" */
  const char* version;     /* the plugin's own version, e.g. "1.0.0" */
  const char* description; /* one line */
  uint32_t num_components;
  const srl_component* components;
  const void* api; /* srl_env_api* or srl_algo_api*, by `kind` */
} srl_plugin_info;

/* Type of the exported entry point. */
typedef const srl_plugin_info* (*srl_get_plugin_info_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* SRL_ABI_SRL_PLUGIN_H_ */
