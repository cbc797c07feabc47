#include "daemon/driver/driver_library.hpp"

#include <dlfcn.h>

#include <cstring>
#include <stdexcept>
#include <utility>

namespace gravitas::daemon::driver {

namespace {

std::string dl_error() {
  const char* e = ::dlerror();
  return e == nullptr ? "unknown error" : e;
}

}  // namespace

std::shared_ptr<const DriverLibrary> DriverLibrary::load(const std::string& path) {
  if (path.find('/') == std::string::npos) {
    // dlopen would search the library path for a bare name: a driver is named by its file.
    throw std::invalid_argument("driver '" + path +
                                "': give the path of the shared object (e.g. "
                                "/usr/lib/x86_64-linux-gnu/gravitas/libfoo.so)");
  }
  ::dlerror();
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw std::invalid_argument("driver " + path + " cannot be loaded: " + dl_error());
  }
  const auto close = [&] { ::dlclose(handle); };
  ::dlerror();
  void* symbol = ::dlsym(handle, "gravitas_driver_entry");
  if (symbol == nullptr) {
    const std::string why = dl_error();
    close();
    throw std::invalid_argument("driver " + path +
                                " does not export gravitas_driver_entry, so it is not a gravitas "
                                "driver (" +
                                why + "); see docs/DRIVERS.md");
  }
  gravitas_driver_entry_fn entry = nullptr;
  static_assert(sizeof entry == sizeof symbol);
  std::memcpy(&entry, &symbol, sizeof entry);  // POSIX: object to function pointer
  const gravitas_driver_api* api = entry();
  if (api == nullptr) {
    close();
    throw std::invalid_argument("driver " + path + ": gravitas_driver_entry returned no table");
  }
  if (api->abi_version != GRAVITAS_DRIVER_ABI_VERSION) {
    const auto version = api->abi_version;
    close();
    throw std::invalid_argument("driver " + path + " was built for driver ABI version " +
                                std::to_string(version) + "; this gravitasd speaks version " +
                                std::to_string(GRAVITAS_DRIVER_ABI_VERSION) +
                                ": rebuild the driver against this gravitas/driver.h");
  }
  const std::pair<const char*, bool> calls[] = {
      {"open", api->open != nullptr},
      {"describe", api->describe != nullptr},
      {"read", api->read != nullptr},
      {"write", api->write != nullptr},
      {"lock", api->lock != nullptr},
      {"unlock", api->unlock != nullptr},
      {"is_locked", api->is_locked != nullptr},
      {"is_motion_permitted", api->is_motion_permitted != nullptr},
      {"apply_calibration", api->apply_calibration != nullptr},
      {"close", api->close != nullptr},
  };
  for (const auto& [name, present] : calls) {
    if (!present) {
      close();
      throw std::invalid_argument("driver " + path + ": its table has no `" + name +
                                  "` call (every call must be set; one a device cannot do "
                                  "returns GRAVITAS_NOT_SUPPORTED)");
    }
  }
  return std::shared_ptr<const DriverLibrary>(new DriverLibrary(path, handle, api));
}

DriverLibrary::~DriverLibrary() { ::dlclose(handle_); }

std::string DriverLibrary::name() const {
  return api_->name != nullptr ? std::string(api_->name) : path_;
}

}  // namespace gravitas::daemon::driver
