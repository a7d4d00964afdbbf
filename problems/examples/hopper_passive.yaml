# The passive 1D hopper of problems/hopper_passive.json, as YAML: dropped
# from y = 1.3 with the motor locked and an undamped leg spring, a forward
# simulation (paper section III-A, Figs. 2-3).
#   ceres_gait check problems/examples/hopper_passive.yaml
#   ceres_gait solve problems/examples/hopper_passive.yaml
name: hopper_passive
description: >-
  Passive 1D hopper dropped from y = 1.3 with the motor locked and an
  undamped leg spring.
model:
  name: hopper1d
  parameters: {zeta_l: 0.0}   # no leg damping: the energy is conserved
scheme: partial_trapezoid     # or backward_euler
time: {h: 0.1, duration: 6.0} # any two of h, duration, knots
initial_state:
  q: {y: 1.3, l: 1.0, u_l: 0.0}
  qd: {y: 0.0, l: 0.0}
locked_coordinates: [u_l]     # the motor held at its initial position
cost: none                    # a simulation: nothing to minimise
scheme_continuation: false
homotopy:
  num_threads: 1
  initial_relaxation: 1.0e-2
  # At h = 0.5 backward Euler lands exactly on the ground with zero force
  # (phi = lambda = 0), where the relaxed solution is off by sqrt(epsilon).
  final_relaxation: 1.0e-11
  relaxation_reduction: 0.1
