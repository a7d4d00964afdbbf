// The public API of ceres_gait in one include.
//
//   Models          models/hopper1d.h, models/planar_biped.h (and the model
//                   contract of docs/DESIGN.md section 3 for your own),
//                   models/continuous_coordinates.h
//   Residuals       ceres_gait/residual_factories.h: a ceres::CostFunction per
//                   residual of the method, for your own ceres::Problem;
//                   ceres_gait/trajectory_blocks.h: a whole trajectory's
//                   motion model in one call
//   Losses          ceres_gait/loss_functions.h: a loss per residual group
//   Gait problems   ceres_gait/problem_spec.h (problem files),
//                   ceres_gait/builtin_problems.h, ceres_gait/gait_problem.h
//                   (the transcription), homotopy/homotopy_solver.h (the
//                   relaxation loop), ceres_gait/multi_start.h
//   Reference       shooting/hybrid_simulation.h (event-driven simulation),
//                   shooting/multiple_shooting.h, shooting/refine.h
//   Results         ceres_gait/gait_analysis.h, ceres_gait/metrics.h,
//                   ceres_gait/result_writer.h, ceres_gait/result_reader.h
#ifndef CERES_GAIT_CERES_GAIT_CERES_GAIT_H_
#define CERES_GAIT_CERES_GAIT_CERES_GAIT_H_

#include "ceres_gait/builtin_problems.h"
#include "ceres_gait/gait_analysis.h"
#include "ceres_gait/gait_problem.h"
#include "ceres_gait/loss_functions.h"
#include "ceres_gait/metrics.h"
#include "ceres_gait/multi_start.h"
#include "ceres_gait/problem_spec.h"
#include "ceres_gait/residual_factories.h"
#include "ceres_gait/result_reader.h"
#include "ceres_gait/result_writer.h"
#include "ceres_gait/trajectory.h"
#include "ceres_gait/trajectory_blocks.h"
#include "homotopy/homotopy_solver.h"
#include "models/continuous_coordinates.h"
#include "models/hopper1d.h"
#include "models/planar_biped.h"
#include "residuals/augmented_lagrangian_cost_function.h"
#include "shooting/hybrid_simulation.h"
#include "shooting/multiple_shooting.h"
#include "shooting/refine.h"

#endif  // CERES_GAIT_CERES_GAIT_CERES_GAIT_H_
