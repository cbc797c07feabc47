/*
 * gravitas/driver.h: the C ABI between gravitasd and a hand-controller driver.
 *
 * A driver is a shared object that exports one function, gravitas_driver_entry(), returning a
 * table of calls. gravitasd loads it with dlopen() (`driver = "/path/libfoo.so"` in a
 * [[device]] table), checks `abi_version` against GRAVITAS_DRIVER_ABI_VERSION and refuses a
 * table of another version or with a missing call. Only C types cross this boundary: fixed-size
 * structs of doubles, int32_t and char arrays, so a driver may be written in C, C++ or anything
 * with a C calling convention, and built with another compiler than gravitasd.
 *
 * Units are in the names: volts (sensor), amperes (motor current), seconds (device time),
 * radians per volt (sensor gain). Joint indices are 0-based and < joint_count.
 *
 * Threading: a handle is used by one thread at a time. gravitasd calls open/describe/
 * apply_calibration/close from its main thread while no cycle runs, and read/write/lock/unlock/
 * is_locked/is_motion_permitted from the thread that runs the device's cycle; it never calls two
 * functions on one handle concurrently. Handles of different devices may be used from different
 * threads at the same time, so a driver keeps no unsynchronised state outside its handle.
 *
 * Timing: read() returns the latest sample and write() latches the currents for the next period
 * (zero-order hold). A driver of real hardware returns from write() once the command is latched;
 * gravitasd paces the loop itself (--pace realtime). No call may block for longer than a period
 * except open, apply_calibration (it may write non-volatile memory; under a second) and close.
 *
 * Safety: is_motion_permitted() is asked before a calibration moves a joint; a driver answers
 * from its operator-present or handle sensor. When the device is taken over during a cycle,
 * write() returns GRAVITAS_NOT_PERMITTED and the cycle ends with every joint locked. A driver
 * must also enforce its own hardware limits: gravitasd clips currents to the description's
 * limits, but a driver must not rely on a well-behaved caller to protect its device.
 *
 * Documentation with a minimal example: docs/DRIVERS.md. The simulator plugin
 * (plant/driver/simulator_driver.cpp) is the reference implementation.
 */
#ifndef GRAVITAS_DRIVER_H
#define GRAVITAS_DRIVER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped on every incompatible change of the structs or the table below. */
#define GRAVITAS_DRIVER_ABI_VERSION 1
#define GRAVITAS_DRIVER_MAX_JOINTS 6
#define GRAVITAS_DRIVER_NAME_SIZE 64
#define GRAVITAS_DRIVER_MAX_GRAVITY_TERMS 32

/* Status of every call. */
typedef int32_t gravitas_status;
#define GRAVITAS_OK 0               /* the call did what it was asked */
#define GRAVITAS_ERROR 1            /* the device failed or refused; nothing changed */
#define GRAVITAS_INVALID_ARGUMENT 2 /* bad joint index, malformed struct or config */
#define GRAVITAS_NOT_SUPPORTED 3    /* the driver does not implement this call */
#define GRAVITAS_NOT_PERMITTED 4    /* motion is not permitted (operator present, taken over) */

/* Per-channel validity of one sample. */
#define GRAVITAS_CHANNEL_OK 0
#define GRAVITAS_CHANNEL_SATURATED 1 /* outside the ADC span; the value is clipped */
#define GRAVITAS_CHANNEL_INVALID 2   /* not a number (dead channel, converter fault) */

/* What the driver knows of one joint a priori: CAD, datasheet, limits. */
typedef struct gravitas_joint_description {
  char name[GRAVITAS_DRIVER_NAME_SIZE];
  double origin_m[3];      /* joint frame origin in the parent frame at zero angle */
  double rotation[9];      /* parent-from-joint rotation at zero angle, row-major */
  double com_direction[3]; /* unit vector towards the link's centre of mass, joint frame */
  double limit_min_v;      /* sensor voltage at one mechanical stop */
  double limit_max_v;      /* sensor voltage at the other */
  double adc_min_v;        /* ADC input span */
  double adc_max_v;
  double differentiator_gain_s; /* differentiator volts per (sensor volt per second) */
  double joint_drum_radius_m;
  double motor_capstan_radius_m;
  double torque_constant_n_m_per_a;
  double current_limit_a;        /* gravitasd never commands more than this per motor */
  double pretension_n;           /* nominal tendon tension at rest */
  double velocity_limit_v_per_s; /* 0: not stated; carried, the driver enforces it */
} gravitas_joint_description;

typedef struct gravitas_device_description {
  char name[GRAVITAS_DRIVER_NAME_SIZE];
  double period_s;            /* sampling period of read()/write(), e.g. 1e-3 */
  double gravity_m_per_s2[3]; /* gravity in the base frame */
  int32_t joint_count;        /* 1..GRAVITAS_DRIVER_MAX_JOINTS */
  gravitas_joint_description joints[GRAVITAS_DRIVER_MAX_JOINTS];
} gravitas_device_description;

/* One sample of every joint's analog sensors. */
typedef struct gravitas_sensor_reading {
  double time_s; /* device time of the sample */
  double position_v[GRAVITAS_DRIVER_MAX_JOINTS];
  double velocity_v_per_s[GRAVITAS_DRIVER_MAX_JOINTS]; /* differentiator output / its gain */
  uint8_t position_status[GRAVITAS_DRIVER_MAX_JOINTS]; /* GRAVITAS_CHANNEL_* */
  uint8_t velocity_status[GRAVITAS_DRIVER_MAX_JOINTS];
} gravitas_sensor_reading;

/* Motor currents for the next period: motor A pulls towards increasing sensor voltage, motor B
 * towards decreasing. Non-negative, at most the joint's current_limit_a. */
typedef struct gravitas_motor_command {
  double current_a_amp[GRAVITAS_DRIVER_MAX_JOINTS];
  double current_b_amp[GRAVITAS_DRIVER_MAX_JOINTS];
} gravitas_motor_command;

/* One term of the gravity-compensation model: a first moment along a direction fixed in a
 * joint's frame (torque on joint i is the gravity moment of every term on joints >= i). */
typedef struct gravitas_gravity_term {
  int32_t joint; /* 0-based joint whose frame carries the direction */
  double direction[3];
  double first_moment_kg_m;
} gravitas_gravity_term;

/* An accepted calibration, handed to the device so its own application can use it:
 * theta_deg = gain_deg_per_v * sensor_v + offset_deg for each joint. */
typedef struct gravitas_calibration {
  uint64_t version; /* increases with every calibration gravitasd applies to this device */
  int32_t joint_count;
  double gain_deg_per_v[GRAVITAS_DRIVER_MAX_JOINTS];
  double offset_deg[GRAVITAS_DRIVER_MAX_JOINTS];
  int32_t gravity_term_count;
  gravitas_gravity_term gravity_terms[GRAVITAS_DRIVER_MAX_GRAVITY_TERMS];
} gravitas_calibration;

typedef struct gravitas_driver gravitas_driver; /* the driver's own handle, opaque here */

typedef struct gravitas_driver_api {
  uint32_t abi_version; /* GRAVITAS_DRIVER_ABI_VERSION the driver was built against */
  const char* name;     /* for messages, e.g. "gravitas-simulator" */

  /* Opens the device named by `config` (the [[device]] table's driver_config, a driver-defined
   * string, never NULL). On failure returns non-OK with a NUL-terminated reason in `error`. */
  gravitas_status (*open)(const char* config, gravitas_driver** handle, char* error,
                          size_t error_size);
  /* Fills the description; GRAVITAS_NOT_SUPPORTED: gravitasd reads the device file instead. */
  gravitas_status (*describe)(gravitas_driver* handle, gravitas_device_description* out);
  gravitas_status (*read)(gravitas_driver* handle, gravitas_sensor_reading* out);
  gravitas_status (*write)(gravitas_driver* handle, const gravitas_motor_command* command);
  /* Engage / release the brake of one joint. A locked joint holds its angle. */
  gravitas_status (*lock)(gravitas_driver* handle, int32_t joint);
  gravitas_status (*unlock)(gravitas_driver* handle, int32_t joint);
  gravitas_status (*is_locked)(gravitas_driver* handle, int32_t joint, int32_t* locked);
  /* *permitted = 1 when nothing stops the device from moving; else 0 and a reason. */
  gravitas_status (*is_motion_permitted)(gravitas_driver* handle, int32_t* permitted, char* reason,
                                         size_t reason_size);
  /* Stores an accepted calibration in the device; GRAVITAS_NOT_SUPPORTED is allowed. */
  gravitas_status (*apply_calibration)(gravitas_driver* handle,
                                       const gravitas_calibration* calibration);
  /* Brakes every joint and releases the device; the handle is invalid afterwards. */
  void (*close)(gravitas_driver* handle);
} gravitas_driver_api;

/* The one exported symbol. Returns a table with static storage duration. */
typedef const gravitas_driver_api* (*gravitas_driver_entry_fn)(void);
const gravitas_driver_api* gravitas_driver_entry(void);

#ifdef __cplusplus
}
#endif

#endif /* GRAVITAS_DRIVER_H */
