#pragma once
// A driver plugin loaded with dlopen (gravitas/driver.h): its entry point called once, its table
// checked (ABI version, every call present) before anything else uses it. Refusals are
// std::invalid_argument naming the file and what to do.

#include <memory>
#include <string>

#include "gravitas/driver.h"

namespace gravitas::daemon::driver {

class DriverLibrary {
 public:
  /// Loads `path` (a shared object exporting gravitas_driver_entry). Throws
  /// std::invalid_argument when it cannot be loaded, lacks the symbol, returns no table, was
  /// built for another ABI version, or its table lacks a call.
  [[nodiscard]] static std::shared_ptr<const DriverLibrary> load(const std::string& path);

  ~DriverLibrary();
  DriverLibrary(const DriverLibrary&) = delete;
  DriverLibrary& operator=(const DriverLibrary&) = delete;

  [[nodiscard]] const gravitas_driver_api& api() const { return *api_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  /// The table's name, for messages ("gravitas-simulator").
  [[nodiscard]] std::string name() const;

 private:
  DriverLibrary(std::string path, void* handle, const gravitas_driver_api* api)
      : path_(std::move(path)), handle_(handle), api_(api) {}
  std::string path_;
  void* handle_;
  const gravitas_driver_api* api_;
};

}  // namespace gravitas::daemon::driver
