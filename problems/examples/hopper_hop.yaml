# The active 1D hopper's periodic hop (paper section III-B, Fig. 4): apex
# height y(t0) = 1.3, minimal positive actuator work W, a free time step.
#   ceres_gait check problems/examples/hopper_hop.yaml
#   ceres_gait solve problems/examples/hopper_hop.yaml --apex_height=1.4
name: hopper_hop
model: {name: hopper1d}
scheme: partial_trapezoid
time:
  knots: 40
  h: 0.06       # the start of the free time step
  free: true    # h is a decision variable in [h_min, h_max]
  h_min: 0.01
  h_max: 0.2
initial_state:
  q: {y: 1.3, l: 1.0}
  qd: {y: 0.0, l: 0.0}
periodic: true  # q, q' of the last knot equal those of the first
cost: positive_work
homotopy:
  num_threads: 1
  initial_relaxation: 1e-2
  final_relaxation: 1e-9
  max_iterations_per_stage: 200
  mesh_continuation_knots: 100
