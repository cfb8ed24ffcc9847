# motor/: the Motor Control module, sig-motor (issue 9; paper 1 §3: "Motor Control is activated by
# Focus-of-Attention module and generates PWM signals to DC motors"; SIG's body yaw is a DC motor
# read by a potentiometer). Each part is a static library sigtrack_motor_<part> (alias
# sigtrack::motor_<part>) with its headers under motor/<part>/include/sigtrack/motor/.
#   core      the types the parts hand each other (header only: readings, PWM, limits, modes)
#   control   trapezoidal profile, PID with anti-windup and feed-forward, dead-band, watchdog,
#             the command gate (only the attention node) and the config reader
#   plant     the DC gear motor model and the noisy, quantised potentiometer (the simulated body)
#   backends  sim | sysfs (Linux PWM + GPIO direction + IIO ADC) | replay (a motor log)
#   app       the sig-motor executable
sigtrack_add_module(motor PARTS control plant backends CORE_DEPS sigtrack::clock)
