# The simulated lab as data: the table, the bin, cameras, lights, the robot's end
# effectors, the probing motions and the numerical settings. Units: metres,
# seconds, newtons, degrees. Object specs live in library/.

image: {width: 640, height: 480}

table:
  size: [1.0, 0.8]              # full x, y extent of the top
  height: 0.75                  # world z of the top surface
  thickness: 0.04
  # A saturated magenta: far in colour from every object of the library,
  # including white, beige, gray, black and see-through ones.
  rgba: [0.58, 0.16, 0.58, 1.0]
  friction: 0.9

# The open box the objects are packed into; part of the empty-table background. Its inside is
# 0.290 x 0.154 m with 0.160 m walls: the paper's rods of 0.25 m and its 0.21 x 0.15 m paper fit as they
# are, the 0.30 m cable only bent, the 0.25 x 0.18 m cloth and the 0.16 m film disc only folded.
bin:
  center: [0.33, 0.25]          # x, y on the table
  size: [0.306, 0.170, 0.168]   # outer x, y, z (inner: minus two walls across, one floor up)
  wall: 0.008
  rgba: [0.25, 0.32, 0.38, 1.0]

layout:
  area: [[-0.45, 0.18], [-0.36, 0.36]]   # x range, y range where object centres may go (clear of the bin)
  margin: 0.02                  # minimum gap between footprints
  max_side_occlusion: 0.35      # at most this fraction of an object's side-view box may be covered by nearer objects
  attempts: 400

cameras:
  top:  {pos: [0.0, 0.0, 1.90], lookat: [0.0, 0.0, 0.75], up: [0.0, 1.0, 0.0], fovy: 45}
  # Elevated oblique front view, so objects behind others stay visible.
  side: {pos: [0.0, -0.88, 1.36], lookat: [0.0, 0.0, 0.75], up: [0.0, 0.0, 1.0], fovy: 50}

lights:
  - {pos: [0.4, -0.5, 2.4], lookat: [0.0, 0.0, 0.75], diffuse: 0.55, castshadow: true}
  - {pos: [-0.6, 0.4, 2.2], lookat: [0.0, 0.0, 0.75], diffuse: 0.30, castshadow: false}
ambient: 0.35

jitter:                         # drawn from the seed
  camera_pos: 0.015             # ± metres per axis
  camera_lookat: 0.01
  camera_fovy: 1.0              # ± degrees
  light_pos: 0.25
  light_diffuse: 0.10           # ± fraction
  station_offset: 0.01          # ± metres: the robot puts an object down at the station only roughly centred
  station_yaw: 4.0              # ± degrees, and only roughly squared

# The probing station: a clear table with its own top and side cameras. The robot
# carries the object there, squares its long side with the station's x axis,
# probes it and carries it back.
station:
  table: {size: [0.7, 0.5], height: 0.75, thickness: 0.04}
  cameras:
    top:  {pos: [0.0, 0.0, 1.40], lookat: [0.0, 0.0, 0.75], up: [0.0, 1.0, 0.0], fovy: 45}
    # Near-horizontal view from the front, as in the paper's probing images.
    side: {pos: [0.0, -0.46, 0.87], lookat: [0.0, 0.0, 0.80], up: [0.0, 0.0, 1.0], fovy: 45}
  lights:
    - {pos: [0.3, -0.6, 1.9], lookat: [0.0, 0.0, 0.75], diffuse: 0.55, castshadow: true}
    - {pos: [-0.5, 0.3, 1.8], lookat: [0.0, 0.0, 0.75], diffuse: 0.30, castshadow: false}

end_effector:
  rgba: [0.05, 0.75, 0.85, 1.0]          # cyan, a colour no object has
  wrist_rgba: [0.10, 0.45, 0.55, 1.0]
  # Force limits per axis (N) and per wrist axis (N m). The arm that holds an object braces harder than
  # the one that moves, so a stiff object stops the moving arm instead of swinging the holding one.
  moving: {max_force: 25.0, max_torque: 1.0}
  holding: {max_force: 80.0, max_torque: 12.0}
  kp: 3000.0                              # N/m position gain
  kp_rot: 60.0                            # N m/rad
  damping_ratio: 1.0
  pad_radius: 0.018                       # pushing pad
  home_offset: [0.0, 0.0, 0.09]           # parked this far above the grasp point
  park_spread: 0.07                       # parked end effectors stand this far beyond the grasp points
  push_park: [0.0, 0.13, 0.08]            # the pushing pad parks behind and above the object, out of the top view

actions:
  grasp_inset: 0.08                       # grasp this fraction of the length in from each end
  settle: 0.35                            # s, before anything happens
  approach: 0.6
  deform: 1.2
  hold: 0.3
  recover: 0.7
  release: 0.5
  final_settle: 0.7
  bend:   {angle: 170.0, recover_fraction: 0.5}   # total turning of the rod, and how much of it recover undoes before letting go
  # recover unfolds back past upright (90), then lets go; before that the holding gripper presses the crease
  # (motion.crease_segments): it rises `lift` m, comes down at `speed` m/s with its pad `offset` m short of the
  # fold line until it feels `force` N, holds `press` s and takes its edge again; `move` s per leg of the rest
  # flap_inset: how far in from the edge the moving gripper takes a flap (Lab.probe's flap; the half fold
  # takes it grasp_inset of the length in), m
  fold:   {angle: 172.0, recover_to: 70.0, clearance: 0.004, flap_inset: 0.015,
           crease: {lift: 0.05, offset: 0.02, force: 6.0, speed: 0.05, move: 0.15, press: 0.2}}
  # A push is force-limited: the pad goes no deeper once the arm feels force_limit (N), below the moving
  # arm's 25 N so that a stiff object stops it before the servo saturates; soft objects press at 19 N or less.
  push:   {depth_fraction: 0.45, clearance: 0.01, force_limit: 22.0}

simulation:
  timestep: 0.002
  rod_segments: 12
  sheet_strips: 14
  solid_layers: 4
  # Instability checks; a probe that trips one fails with the object's name.
  # m/s of any object body. A limp sheet's free edge, let go at the end of recover, whips onto the table at up
  # to 6.4 m/s (the chain falls without air to slow it): a 40 cm napkin and a 40 cm, 4 mm neoprene sheet tripped
  # a 6 m/s limit and were decided right without it. A rod that snaps back faster is given a shorter step
  # (ranges.timestep_for), and a part passing through the table trips max_penetration.
  max_speed: 10.0
  max_penetration: 0.006                  # m into the table or another geom
  max_escape: 0.5                         # m an object may travel from the station centre

# Carrying out a plan (lab/execution.py): mocap grippers with welded grasps, a force-limited pad.
execution:
  bin_camera: {height: 2.2, fovy: 10.5, image: [320, 240]}   # RGB-D camera straight above the bin
  bin_side_camera: {offset: [0.0, -0.34, 0.42]}                        # oblique close-up of the bin
  video: {width: 320, height: 240, interval: 0.1}                      # side camera, one frame per 0.1 s simulated
  speed: 0.7                   # m/s: grippers' top speed between poses
  min_move: 0.2                # s: the shortest motion
  approach_height: 0.04        # m above a grasp point before going down to it
  carry_clearance: 0.035       # m: a held object's bottom stays this far above the rim while carried
  release_clearance: 0.006     # m above the surface below when the grippers open
  contact_stop: 1.0            # N: lowering stops once the held object's contacts carry this much
  lift: 0.04                   # m: lifted this far first, then the slip check looks at the table
  grasp_inset: 0.08            # fraction of a 1D / 2D object's length in from each end where it is held
  grasp_reach: 0.05            # m: a gripper closes on the object's piece nearest its fingers within this
  settle: 0.3                  # s after each release
  initial_settle: 0.3
  final_settle: 1.0
  bend_angle: 172.0            # degrees the rod turns from end to end
  # a springy fold (an elastic film) is laid with its fold line along a long wall and opened to release_angle
  # (degrees, 180 = still folded) before the grippers let go, so the wall holds the flap it springs open to;
  # or, where that leaves its top lower, along the bin's middle and opened to flat_release_angle, to lie across
  # the bin (a film wider than the bin lies tilted: flat_rise, m, is what it is taken to rise)
  fold: {angle: 176.0, clearance: 0.004, wall_gap: 0.008, release_angle: 100.0, flat_release_angle: 25.0,
         flat_rise: 0.045}
  springy_torque: 0.05         # N m: a bend or fold whose moved gripper feels more than this is springy
  push: {force_limit: 22.0, speed: 0.06, depth_fraction: 0.6, hold: 0.3}
  max_retries: 2               # attempts after the first for a step whose result the cameras find wrong
  heightmap_cell: 0.004        # m
  sleep_tolerance: 0.002       # m/s: objects slower than this may sleep (MuJoCo skips them) until touched
  placement_step: 0.005        # m between candidate positions in the bin
  placement_margin: 0.008      # m kept between a placed footprint and the walls
  flat_bed: 0.008              # m: the most a sheet's bed may vary under it
  support: 0.5                 # fraction of a solid's footprint that must rest at its resting level
  in_bin_tolerance: 0.002      # m: how far past a wall or above the rim still counts as in the bin
  rim_tolerance: 0.004         # m: the cameras report "above the rim" past this
  damage: {hinge: 0.1, slide: 0.0004}   # rad, m: permanent change of one joint that counts as damage
