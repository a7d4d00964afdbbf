// The public API of ceres_gait in one include.
//
//   Models          ceres_gait/models/hopper1d.h,
//   ceres_gait/models/planar_biped.h, planar_quadruped.h (and the model
//                   contract of docs/embedding.md, "User models" for your own),
//                   ceres_gait/models/continuous_coordinates.h
//   Residuals       ceres_gait/transcription/residual_factories.h: a
//   ceres::CostFunction per
//                   residual of the method, for your own ceres::Problem;
//                   ceres_gait/transcription/trajectory_blocks.h: a whole
//                   trajectory's motion model in one call
//   Losses          ceres_gait/transcription/loss_functions.h: a loss per
//   residual group Gait problems   ceres_gait/transcription/problem_spec.h
//   (problem files),
//                   ceres_gait/transcription/builtin_problems.h,
//                   ceres_gait/transcription/gait_problem.h (the
//                   transcription), ceres_gait/homotopy/homotopy_solver.h (the
//                   relaxation loop), ceres_gait/homotopy/multi_start.h
//   Reference       ceres_gait/shooting/hybrid_simulation.h (event-driven
//   simulation),
//                   ceres_gait/shooting/multiple_shooting.h,
//                   ceres_gait/studies/refine.h
//   Results         ceres_gait/analysis/gait_analysis.h,
//   ceres_gait/transcription/metrics.h,
//                   ceres_gait/io/result_writer.h,
//                   ceres_gait/io/result_reader.h
#ifndef CERES_GAIT_CERES_GAIT_H_
#define CERES_GAIT_CERES_GAIT_H_

#include "ceres_gait/analysis/gait_analysis.h"
#include "ceres_gait/homotopy/homotopy_solver.h"
#include "ceres_gait/homotopy/multi_start.h"
#include "ceres_gait/io/provenance.h"
#include "ceres_gait/io/result_reader.h"
#include "ceres_gait/io/result_writer.h"
#include "ceres_gait/models/continuous_coordinates.h"
#include "ceres_gait/models/hopper1d.h"
#include "ceres_gait/models/planar_biped.h"
#include "ceres_gait/models/planar_quadruped.h"
#include "ceres_gait/residuals/augmented_lagrangian_cost_function.h"
#include "ceres_gait/shooting/hybrid_simulation.h"
#include "ceres_gait/shooting/multiple_shooting.h"
#include "ceres_gait/studies/refine.h"
#include "ceres_gait/transcription/builtin_problems.h"
#include "ceres_gait/transcription/gait_problem.h"
#include "ceres_gait/transcription/loss_functions.h"
#include "ceres_gait/transcription/metrics.h"
#include "ceres_gait/transcription/problem_spec.h"
#include "ceres_gait/transcription/residual_factories.h"
#include "ceres_gait/transcription/trajectory.h"
#include "ceres_gait/transcription/trajectory_blocks.h"

#endif  // CERES_GAIT_CERES_GAIT_H_
