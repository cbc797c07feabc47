// Broken driver plugins for the loader's refusals, one per compile definition:
//   BROKEN_VERSION       a table of another ABI version
//   BROKEN_MISSING_CALL  a table without `read`
//   BROKEN_NO_ENTRY      no gravitas_driver_entry at all
#include "gravitas/driver.h"

namespace {

gravitas_status no_open(const char*, gravitas_driver**, char*, size_t) { return GRAVITAS_ERROR; }
gravitas_status no_describe(gravitas_driver*, gravitas_device_description*) {
  return GRAVITAS_ERROR;
}
[[maybe_unused]] gravitas_status no_read(gravitas_driver*, gravitas_sensor_reading*) {
  return GRAVITAS_ERROR;
}
gravitas_status no_write(gravitas_driver*, const gravitas_motor_command*) { return GRAVITAS_ERROR; }
gravitas_status no_joint(gravitas_driver*, int32_t) { return GRAVITAS_ERROR; }
gravitas_status no_is_locked(gravitas_driver*, int32_t, int32_t*) { return GRAVITAS_ERROR; }
gravitas_status no_permission(gravitas_driver*, int32_t*, char*, size_t) { return GRAVITAS_ERROR; }
gravitas_status no_apply(gravitas_driver*, const gravitas_calibration*) {
  return GRAVITAS_NOT_SUPPORTED;
}
void no_close(gravitas_driver*) {}

#ifdef BROKEN_VERSION
constexpr uint32_t kVersion = GRAVITAS_DRIVER_ABI_VERSION + 98;
#else
constexpr uint32_t kVersion = GRAVITAS_DRIVER_ABI_VERSION;
#endif

#ifdef BROKEN_MISSING_CALL
constexpr auto kRead = nullptr;
#else
constexpr auto kRead = no_read;
#endif

[[maybe_unused]] constexpr gravitas_driver_api kApi{
    kVersion, "broken", no_open,      no_describe,   kRead,    no_write,
    no_joint, no_joint, no_is_locked, no_permission, no_apply, no_close};

}  // namespace

#ifndef BROKEN_NO_ENTRY
extern "C" __attribute__((visibility("default"))) const gravitas_driver_api* gravitas_driver_entry(
    void) {
  return &kApi;
}
#else
extern "C" __attribute__((visibility("default"))) int not_a_gravitas_driver(void) { return 0; }
#endif
