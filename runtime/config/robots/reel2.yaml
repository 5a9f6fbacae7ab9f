# REEL II: the robotic eel of Cortes, Martinez, Ostrowski and McIsaac (five links, four joints).
#
# This file is the robot configuration Anguilla uses when no `--config FILE` is given; it is
# built into the `anguilla` binary. To describe another robot, write a file that lists only
# the keys that differ: every key left out keeps the value below. Example (robots/mine.yaml):
#
#   name: mini
#   units: {metres_per_unit: 0.05}
#   can: {interface: can1, node_ids: [11, 12, 13, 14]}
#
# Every value is checked on load. A key this file does not know, a value of the wrong type
# (text where a number belongs, a list where a section belongs), a number that is not finite
# (.nan, .inf) or outside its range below is refused with the file, the line, the key and the
# reason, e.g.
#   mine.yaml:3: control.rate_hz: must be in [10, 2000] Hz (got 0)
# Ranges read [a, b] (both ends allowed) or (a, b] (a itself not allowed).
#
# Units. Everything an operator sees (missions, DDS topics, logs, this file outside `model`)
# is SI: metres, seconds, radians, hertz, kilograms. The `model` section alone is in the units
# of the nondimensional model of the paper; the `units` section says what one model unit is
# in SI. REEL II's model is stated at 1 model length unit = 1 m, 1 model time unit = 1 s.

# Robot name: the DDS topic namespace (rt/<name>/state, rt/<name>/pose, ...).
# [a-z][a-z0-9_]{0,31}: a lower-case letter, then up to 31 lower-case letters, digits or _.
name: eel

# The planning model: a planar chain of identical rigid links, in model units (see `units`).
model:
  links: 5            # number of links n, 3..12; the robot has n - 1 joints
  body_link: -1       # link carrying the body frame, 0 = head end; -1 = the middle (n / 2)
  half_length: 1.0    # d: each link is 2 d long [model length], (0, 1000]
  mass: 1.0           # m: mass of one link [model mass], (0, 1e6]
  inertia: 0.37       # J: inertia of one link about its centre [model mass x length^2], (0, 1e6]
  mu_perp: 18.0       # drag coefficient across a link [model units], [0, 1e6]
  mu_par: 1.8         # drag coefficient along a link [model units], [0, 1e6]
  drag: linear        # drag law the gait solver plans with: linear (viscous) or quadratic

# The physical scale of the model: one model unit in SI. Each in [1e-6, 1e6].
units:
  metres_per_unit: 1.0     # one model length unit [m]
  seconds_per_unit: 1.0    # one model time unit [s]
  kilograms_per_unit: 1.0  # one model mass unit [kg]

# Joint limits every gait and every setpoint must respect, in the model's joint order
# (head to tail skipping the body link; REEL II: the paper's phi1, phi2, phi4, phi5).
# min_angle and max_angle are one number for every joint or a list with one per joint.
joints:
  min_angle: -1.4          # lowest joint angle [rad], in [-pi, pi], below max_angle
  max_angle: 1.4           # highest joint angle [rad], in [-pi, pi]
  max_velocity: 2.5        # |joint velocity| [rad/s], (0, 100]; the CAN master clamps to it
  max_acceleration: 20.0   # |joint acceleration| [rad/s^2], (0, 10000]

# The CiA 402 drives on the CAN bus (SocketCAN).
can:
  interface: can0          # SocketCAN interface, 1 to 15 of [A-Za-z0-9_.-] (e.g. can0, vcan0)
  node_ids: [1, 2, 3, 4]   # CANopen node id of each joint's drive, in joint order; 1..127,
                           # all different, one per joint (model.links - 1)
  # Drive position units per joint radian, every drive; |value| in [1, 1e9], negative flips
  # the direction. 65536 / (2 pi): a 16-bit encoder per turn on a direct drive. The joint
  # angle limits times this must fit the drives' 32-bit positions.
  counts_per_radian: 10430.378350470453
  master_node_id: 127                   # the master's own node id (its heartbeat), 1..127,
                                        # not a drive's
  heartbeat_producer_time_s: 0.05       # each drive's heartbeat period [s], whole ms in
                                        # [0.001, 65.535]
  heartbeat_timeout_s: 0.15             # a drive silent this long is lost [s], (producer time, 60]
  master_heartbeat_time_s: 0.05         # the master's heartbeat period [s], [0.001, 10]
  # A drive that hears no master heartbeat for this long quick-stops [s]; whole ms in
  # [0.001, 65.535], above master_heartbeat_time_s + one control period.
  drive_heartbeat_consumer_time_s: 0.2
  following_error_limit_rad: 0.3        # |commanded - actual| reported above this [rad],
                                        # [0, pi]; 0 = off
  sdo_timeout_s: 0.1                    # per SDO transfer [s], (0, 10]
  boot_timeout_s: 3.0                   # from start to every drive's boot-up [s], (0, 60]

# The control loop.
control:
  # Control loop and CAN SYNC rate [Hz], [10, 2000]; the period 1 / rate must be
  # m x 10^e s with m in 1..255 and e in -3..-6 (CiA 402 interpolation period), e.g. 100,
  # 125, 200, 250, 400, 500, 1000 Hz.
  rate_hz: 200.0
  # A drive whose feedback answers no SYNC for this long is silent: the run quick-stops every
  # drive [s], [0.001, 10]; never fewer than two SYNCs.
  feedback_timeout_s: 0.05

# The gaits: truncated Fourier series of the joint velocities.
gait:
  period_s: 6.283185307179586   # gait period T [s], (0.1, 600]; REEL II: 2 pi s
  harmonics: 5                  # F, harmonics per joint, 1..12

# The basis solver (Ceres) that computes a gait.
solver:
  tolerance: 1.0e-6   # terminal error |z(T) - z_f| to reach [model units], (0, 1]
  time_limit_s: 2.0   # wall-clock time allowed per solve in real-time runs [s], (0, 600]
  max_jacobians: 2000 # work allowed per solve, in end-state Jacobians, 0..1000000 (0 = no cap).
                      # Stepped runs (--fast, check, test) are capped by it alone, so they give
                      # the same gaits on any host; real-time runs by both

# The state estimator: model-based propagation fused with external pose fixes.
estimator:
  pose_process_noise: 1.0e-4       # position and heading random walk [model length^2 / time],
                                   # [0, 1e6]
  momentum_process_noise: 1.0e-2   # momentum random walk [model momentum^2 / time], [0, 1e6]
  joint_angle_std_rad: 1.0e-3      # measured joint angle noise [rad], (0, 1]
  fix_position_std_m: 0.02         # expected noise of a pose fix, x and y [m], (0, 100]
  fix_heading_std_rad: 0.02        # expected noise of a pose fix, heading [rad], (0, pi]
  outlier_gate: 16.27              # chi-square (3 dof) gate on a fix's Mahalanobis distance,
                                   # (0, 1e6]; 16.27: p = 0.001
  history_s: 2.0                   # how late a fix may arrive and still be applied [s], [0, 60]

# The simulated tracker used with --sim: a camera over the tank sending pose fixes.
tracker:
  rate_hz: 5.0            # fixes per second [Hz], [0, 1000]; 0 = no fixes
  position_std_m: 0.02    # noise on x and y [m], [0, 100]
  heading_std_rad: 0.02   # noise on the heading [rad], [0, pi]
  latency_s: 0.1          # a fix taken at t arrives at t + latency [s], [0, 10]

# The safety supervisor: OK / DEGRADED / STOPPED (docs/safety.md).
supervisor:
  fallback_streak: 3        # solver fallbacks in a row that make the state DEGRADED, 0..1000; 0 = never
  fix_timeout_s: 2.0        # no pose fix for longer: DEGRADED [s], [0, 3600]; 0 = never. The watch
                            # starts at the first fix (at start with the simulated tracker on)
  deadline_miss_streak: 10  # late control cycles in a row: safe stop, 0..100000; 0 = never

# The simulated joint driver (`anguilla sim`, --sim): drives, servos and the eel's physics.
# The simulated body is `model` with the drag law and coefficients below.
sim:
  drag: quadratic        # the plant's drag law: linear or quadratic (the paper's eq. 1)
  mu_perp: 18.0          # plant drag coefficient across a link [model units], [0, 1e6]
  mu_par: 1.8            # plant drag coefficient along a link [model units], [0, 1e6]
  servo:                 # each joint's position servo (PD loop with velocity feedforward)
    inertia: 0.02        # joint plus reflected rotor inertia [kg m^2], (0, 1000]
    bandwidth_hz: 15.0   # position loop natural frequency [Hz], (0, 1000];
                         # 2 pi bandwidth x servo_period_s must stay below 1
    damping_ratio: 1.0   # zeta, (0, 10]
    max_velocity: 3.0    # the drive's own speed limit [rad/s], (0, 1000]; above
                         # joints.max_velocity
    max_torque: 10.0     # [N m], (0, 1e6]
  encoder:
    noise_std: 0.0       # white noise on reported positions [rad], [0, 1]; 0 = off
    resolution: 0.0      # quantisation of reported positions [rad], [0, 1]; 0 = counts only
  servo_period_s: 0.001  # the drives' servo step [s], [1e-5, 0.1]
  physics_period_s: 0.005  # the body's integration step [s], [1e-5, 0.1]: a whole multiple
                         # of servo_period_s (5 ms agrees with 1 ms to ~2e-6 m per period)
  seed: 1                # encoder noise seed, 0..2^64-1 (drive k uses seed + k)

# The DDS bus (Fast DDS).
dds:
  domain_id: 0           # DDS domain, 0..232; the command line and ROS_DOMAIN_ID may override
  network: false         # false: no packet leaves this machine; true: reach other hosts
  state_rate_hz: 100.0   # state topics published per second [Hz], (0, control.rate_hz]

# anguilla teleop: the deadman, and how far a command may ask per gait period.
teleop:
  deadman_s: 0.5         # DDS cmd_vel: no command for this long while moving = stop [s], [0.05, 60]
  key_deadman_s: 1.0     # keys: the same; above the terminal's key-repeat delay [s], [0.05, 60]
  reach_fraction: 0.8    # commands clamped to this fraction of the waves' reach per period, (0, 1]

# Solved gaits are kept on disk so a mission does not solve the same gait twice.
cache:
  dir: ~/.cache/anguilla/gaits   # folder; a leading ~ is the user's home ($HOME)
  enabled: true                  # false: solve every gait afresh, write nothing
