#include "diagnostics/measured_models.hpp"

namespace gravitas::diagnostics {

// Defined in the generated diagnostics/measured_<model>.cpp files.
extern const MeasuredModel kMeasuredTwoLink;
extern const MeasuredModel kMeasuredSixDof;

const MeasuredModel* measured_model(std::string_view device, int joint_count) {
  for (const MeasuredModel* m : {&kMeasuredTwoLink, &kMeasuredSixDof}) {
    if (m->device == device && m->joint_count == joint_count) return m;
  }
  return nullptr;
}

}  // namespace gravitas::diagnostics
