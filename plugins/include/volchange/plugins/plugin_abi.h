#ifndef VOLCHANGE_PLUGINS_PLUGIN_ABI_H
#define VOLCHANGE_PLUGINS_PLUGIN_ABI_H
/* \file
 * volchange's plugin ABI, version 1: plain C, so that a host built with another compiler, another C++
 * standard library or another PCL can load a plugin.
 *
 * A plugin is a shared library exporting one function, VOLCHANGE_PLUGIN_ENTRY_NAME, of type
 * vc_plugin_entry_fn. It returns a descriptor that lives as long as the library is loaded: the plugin's
 * name, version, ABI version and its actions. Each action declares its parameters (name, type, default,
 * range, help) and its input and output ports (clouds, with the scalar fields read or written).
 *
 * Clouds cross the boundary as vc_cloud: float coordinates relative to a double shift (global =
 * xyz + shift, as CloudCompare and volchange::PointCloud hold them) and named double scalar fields.
 * Nothing is thrown across the boundary: run() returns a status and fills vc_result with an error
 * message, the output clouds and named values; the host hands the result back to the plugin's
 * release_result(), which frees what the plugin allocated.
 *
 * Usage, on the plugin side (C or C++):
 *   VC_EXPORT const vc_plugin* volchange_plugin_v1(void) { return &my_plugin; }
 */

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define VOLCHANGE_PLUGIN_ABI_VERSION 1u
#define VOLCHANGE_PLUGIN_ENTRY_NAME "volchange_plugin_v1"

#if defined(_WIN32)
#define VC_EXPORT __declspec(dllexport)
#else
#define VC_EXPORT __attribute__((visibility("default")))
#endif

typedef enum vc_param_type {
  VC_PARAM_INT = 0,
  VC_PARAM_DOUBLE = 1,
  VC_PARAM_BOOL = 2,   /* "true"/"false", "1"/"0" */
  VC_PARAM_STRING = 3
} vc_param_type;

/* One parameter of an action. Values travel as text (the host checks them against type and range before
 * calling run, so a CLI and a GUI can pass them unchanged); min/max apply to INT and DOUBLE and are
 * ignored when min > max. */
typedef struct vc_param_desc {
  const char* name;
  vc_param_type type;
  const char* default_value;
  double min;
  double max;
  const char* help;
} vc_param_desc;

/* An input or output port: a cloud, and the scalar fields it reads (inputs) or adds (outputs). */
typedef struct vc_port_desc {
  const char* name;
  const char* help;
  const char* const* fields; /* field names; field_count of them */
  size_t field_count;
} vc_port_desc;

/* How a field is best stored in a file; values always travel as double. Same order as
 * volchange::FieldType. */
typedef enum vc_field_type {
  VC_FIELD_INT8 = 0, VC_FIELD_UINT8, VC_FIELD_INT16, VC_FIELD_UINT16, VC_FIELD_INT32, VC_FIELD_UINT32,
  VC_FIELD_INT64, VC_FIELD_UINT64, VC_FIELD_FLOAT32, VC_FIELD_FLOAT64
} vc_field_type;

typedef struct vc_scalar_field {
  const char* name;
  vc_field_type type;
  double* values; /* one per point */
} vc_scalar_field;

typedef struct vc_cloud {
  const char* name; /* the port it belongs to */
  size_t size;
  float* xyz; /* 3 * size, local coordinates */
  double shift[3];
  vc_scalar_field* fields;
  size_t field_count;
} vc_cloud;

typedef struct vc_param_value {
  const char* name;
  const char* value;
} vc_param_value;

/* Return 0 to ask the plugin to stop (it then returns VC_CANCELLED). */
typedef int (*vc_progress_fn)(void* user, const char* stage, double fraction);

typedef enum vc_log_level { VC_LOG_INFO = 0, VC_LOG_WARNING = 1, VC_LOG_ERROR = 2 } vc_log_level;
typedef void (*vc_log_fn)(void* user, vc_log_level level, const char* message);

/* What the host gives run(): one cloud per declared input port, in declaration order, and every declared
 * parameter (defaults filled in by the host). Callbacks may be NULL. */
typedef struct vc_run_args {
  const vc_cloud* inputs;
  size_t input_count;
  const vc_param_value* params;
  size_t param_count;
  vc_progress_fn progress;
  vc_log_fn log;
  void* user;
} vc_run_args;

/* A named number an action reports (a volume, an RMS, a count). */
typedef struct vc_value {
  const char* name;
  double value;
} vc_value;

/* Filled by run(); everything in it belongs to the plugin until release_result(). */
typedef struct vc_result {
  vc_cloud* outputs; /* one per declared output port, in declaration order */
  size_t output_count;
  vc_value* values;
  size_t value_count;
  const char* report; /* human-readable summary, may be NULL */
  const char* error;  /* set when run() did not return VC_OK */
  void* internal;     /* the plugin's own bookkeeping */
} vc_result;

typedef enum vc_status { VC_OK = 0, VC_ERROR = 1, VC_CANCELLED = 2 } vc_status;

typedef struct vc_action {
  const char* name;
  const char* description;
  const vc_param_desc* params;
  size_t param_count;
  const vc_port_desc* inputs;
  size_t input_count;
  const vc_port_desc* outputs;
  size_t output_count;
  vc_status (*run)(const vc_run_args* args, vc_result* result);
} vc_action;

typedef struct vc_plugin {
  uint32_t abi_version; /* VOLCHANGE_PLUGIN_ABI_VERSION the plugin was built with */
  const char* name;
  const char* description;
  const char* version;
  const vc_action* actions;
  size_t action_count;
  void (*release_result)(vc_result* result);
} vc_plugin;

typedef const vc_plugin* (*vc_plugin_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* VOLCHANGE_PLUGINS_PLUGIN_ABI_H */
