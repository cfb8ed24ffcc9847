# sig-motor: turns the body towards the focus of attention and reports its direction
# (paper 1, 3 and 4; paper 2, Table 2). Numbers from the papers cite their place; every other
# number is ours and says why. SIG's body yaw is "a DC motor controlled by a potentiometer"
# (paper 1 2; paper 2 2) driven with PWM (paper 1 3). Overrides: --motor.backend sysfs,
# --motor.profile.max_velocity_deg_s 90, --node.cycle_ms 20 (50 Hz motor states) ...
node:
  name: motor
  cycle_ms: 100                # both papers: a motor event every 100 ms (the MotorState rate)
  status_interval_ms: 1000     # ours
  deployment: deployment.yaml

motor:
  # The only node whose commands are obeyed (DESIGN.md, "Wire format and transport"); it must be
  # in this node's `subscribes` list in the deployment file. Commands arriving from any other
  # subscribed node, or whose header names another node, are refused and logged.
  command_from: attention
  refused_log_interval_ms: 1000  # at most one log line per second per refused sender

  backend: sim                 # sim | sysfs | replay

  control:
    period_ms: 5               # 200 Hz loop: 10x the position loop's bandwidth (~15 rad/s)
    velocity_filter_ms: 20     # first-order filter of the potentiometer's derivative: tames the
                               # ADC noise the kd term would amplify (20 ms ~ 1/(3 x 15 rad/s))
    max_step_ms: 50            # a longer gap between readings is not differentiated
    state_velocity_window_ms: 200  # published velocity: least-squares slope of the readings over
                               # this window; at rest ~0.25 deg/s of noise (below sig-sound's
                               # 1 deg/s motor-noise gate), where the loop's filtered derivative
                               # shows ~10 deg/s; a turn's velocity lags by half the window

  limits:
    min_yaw_deg: -90           # ours: SIG turns to people beside it, not behind it
    max_yaw_deg: 90
    out_of_range_margin_deg: 10  # a potentiometer reading this far past a limit is a fault

  # The yaw potentiometer: a single-turn 300-degree pot (e.g. Bourns 3382 series) across the ADC's
  # 3.3 V reference: 3.3 V / 300 deg = 0.011 V/deg, centred at 1.65 V with the body straight ahead.
  potentiometer:
    volts_at_zero_deg: 1.65
    volts_per_deg: 0.011
    min_valid_v: 0.05          # within 50 mV of a rail: wiper off its track or a broken wire
    max_valid_v: 3.25

  profile:                     # trapezoidal velocity profile (ours): a 60 deg turn in ~0.6 s
    max_velocity_deg_s: 150
    max_acceleration_deg_s2: 800

  # PID on (profile setpoint - potentiometer yaw). Designed on the sim plant below: duty -> body
  # acceleration 33 rad/s^2 per unit duty (12 V / 2.18 ohm * eta N Kt / J), back-EMF damping
  # 1.5 1/s; kp and kd place the closed loop at w_n = 15 rad/s, zeta = 1; ki at w_n / 3.
  pid:
    kp_duty_per_deg: 0.12
    ki_duty_per_deg_s: 0.36
    kd_duty_s_per_deg: 0.015
    integral_limit_duty: 0.2   # anti-windup: the integral never asks for more than 20 % duty

  # Feed-forward from the same motor model (duty = V / 12 V):
  #   kv = Ke N (pi/180) / 12 + b R / (eta N Kt) (pi/180) / 12   back-EMF and viscous friction
  #   ka = J R / (eta N Kt) (pi/180) / 12                        inertia
  #   ks = tau_c R / (eta N Kt) / 12                             Coulomb friction
  # On real hardware: measure them (constant-duty runs) or set them to 0 and raise ki.
  feed_forward:
    kv_duty_per_deg_s: 0.00089
    ka_duty_per_deg_s2: 0.00053
    ks_duty: 0.085

  dead_band:                   # at rest within enter_deg of the goal the PWM is 0 (no hunting
    enter_deg: 0.3             # on potentiometer noise: 1 mV rms = 0.09 deg); control resumes
    exit_deg: 0.8              # beyond exit_deg (hysteresis, ~9 sigma of the noise)

  max_duty: 1.0
  watchdog_ms: 500             # issue 9: no command for 500 ms -> brake and hold position
  command:
    min_interval_ms: 20        # command rate limit (50 Hz); newer commands in between: latest wins

  # The simulated body (backend: sim). Motor: Pololu 37D Metal Gearmotor, 12 V, 50:1 (items
  # #4743/#4753), "37D Metal Gearmotors" datasheet rev 1.2, Pololu Corporation: no-load 200 RPM at
  # 0.2 A, stall (extrapolated) 210 kg mm = 2.06 N m at 5.5 A, at 12 V. Derived:
  #   R  = 12 V / 5.5 A = 2.18 ohm
  #   Ke = (12 V - 0.2 A * 2.18 ohm) / (200 RPM * 50 * 2 pi / 60) = 0.01104 V s/rad; Kt = Ke (SI)
  #   eta = 2.06 N m / (50 * 5.5 A * Kt) = 0.68 (what the gearbox keeps of the motor's torque)
  # The no-load current, 0.2 A, is the gearbox's own Coulomb friction: 0.2 A Kt N eta = 0.075 N m;
  # the body's bearing adds 0.1 N m (guess). Rotor inertia and the body's are not in any datasheet:
  # guesses (a 37 mm motor's rotor ~5e-6 kg m^2; SIG's turning torso and head ~5 kg at ~0.1 m).
  sim:
    seed: 1
    initial_yaw_deg: 0
    step_us: 200               # integration sub-step (the mechanical time constant is ~0.6 s)
    supply_v: 12
    motor:
      resistance_ohm: 2.18
      torque_constant_nm_per_a: 0.01104
      back_emf_v_s_per_rad: 0.01104
      rotor_inertia_kg_m2: 5.0e-6
    gear:
      ratio: 50
      efficiency: 0.68
    load:
      inertia_kg_m2: 0.05
      coulomb_friction_nm: 0.175
      viscous_friction_nm_s_per_rad: 0.01
    end_stops:                 # mechanical stops, beyond the soft limits
      min_deg: -120
      max_deg: 120
    adc:                       # a 12-bit ADC on a 3.3 V reference (0.81 mV = 0.073 deg a count)
      bits: 12
      vref_v: 3.3
      noise_v: 0.001           # 1 mV rms at the wiper (guess: contact noise and PWM pickup)

  # Linux PWM (backend: sysfs). 20 kHz PWM: above hearing, so the motor does not whine into the
  # microphones (paper 1 4.1's motor noise is bad enough).
  sysfs:
    pwm_chip: /sys/class/pwm/pwmchip0
    pwm_channel: 0
    pwm_period_ns: 50000
    invert_direction: false
    export_timeout_ms: 1000    # udev may take a moment to make the exported files writable
    direction_gpio:
      backend: sysfs           # sysfs | gpiod (gpiod only where built with libgpiod)
      sysfs_root: /sys/class/gpio
      chip: /dev/gpiochip0
      line: 17
      active_low: false
    adc_device: /sys/bus/iio/devices/iio:device0
    adc_channel: 0

  # Replay (backend: replay): publish the body yaw of a motor log instead of driving anything.
  replay:
    log:                       # a .siglog or .jsonl holding MotorState events (sig-bag record)
    node: ""                   # only states of this node ("" = any)
