#pragma once
// The second-pose sweep (internal to estimator/): what lets the offset fit tell the first joint's
// own moment from the next joint's when the motors' torque constants differ from the datasheet.

#include <Eigen/Core>
#include <vector>

#include "estimator/calibration.hpp"
#include "estimator/calibration_io.hpp"
#include "estimator/offset_fit.hpp"

namespace gravitas::estimator::procedure {

// With the distal joints locked at one pose, a joint's gravity torque is one sinusoid of its
// angle (an amplitude and a phase). The offset fit shares the first moments between the joints'
// rows, and the rows are torques computed with the datasheet's torque constants: a unit whose
// next joint's motors are a few percent stronger reads that joint's gravity a few percent
// smaller than the first joint's rows predict, and the offsets take the difference (tenths of a
// degree at a 5 % tolerance). A second sweep of the first moving joint with the next one locked
// at another pose gives the first joint's rows a second sinusoid: the change between the two is
// the next joint's subtree alone, in the first joint's torque units, which makes the next
// joint's torque scale identifiable (OffsetFitInput::estimate_scale).

// Drive terms of a joint from its cosine refinement, fed forward on the sweep's reference.
struct DriveTerms {
  double inertia_n_m_s2 = 0.0;  ///< per scaled unit per s^2
  double viscous_n_m_s = 0.0;   ///< per scaled unit per s
  double coulomb_n_m = 0.0;
};

// Moves joint `next` to `pose_scaled` (1 s, PD with its polynomial `next_poly` fed forward) and
// locks it, then sweeps joint `first` (PD with its polynomial `first_poly` and `drive` fed
// forward; PoseSweepOptions' soft start and periods over the gain phase's range) into
// data.pose_sweep. False when a safety check or a stop ended either; every joint ends locked.
bool run_pose_sweep(const CalibrationModel& m, CalibrationData& data, Io& io, int first, int next,
                    double pose_scaled, const Eigen::VectorXd& first_poly,
                    const Eigen::VectorXd& next_poly, const DriveTerms& drive, int step, int steps);

// The offset fit with the second pose: runs the sweep with `next` at +distal_pose_scaled and
// fits again with every segment and the next joint's torque scale free. Returns `first_fit` (the
// fit of the gain phases' sweeps alone, from `fin` and `segments`), leaving both as they were,
// when it failed (then nothing moves), when the sweep did not complete, or when the scale is not
// determined to kMaxScaleSd (a scale the data hardly see would pass its error to every offset);
// otherwise the new fit, with `fin` and `segments` what it was fitted from (the sweep added, the
// scale free), for any later fit of the same problem.
OffsetFit fit_with_pose_sweep(const CalibrationModel& m, CalibrationData& data, Io& io,
                              OffsetFitInput& fin, std::vector<const RecordedSegment*>& segments,
                              const OffsetFit& first_fit, int first, int next,
                              const Eigen::VectorXd& first_poly, const Eigen::VectorXd& next_poly,
                              const DriveTerms& drive, int step, int steps);

}  // namespace gravitas::estimator::procedure
