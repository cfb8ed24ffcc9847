# The backends behind MotorBackend, one file each: sim (the plant), sysfs (Linux PWM + a direction
# GPIO + an IIO ADC), replay (a motor log). The direction GPIO's libgpiod line is built only where
# libgpiod is found (libgpiod-dev in scripts/setup.sh); sysfs GPIO always is.
set(_motor_backend_sources
  src/backend.cpp src/backend_config.cpp src/sim_backend.cpp src/sysfs_backend.cpp
  src/sysfs_gpio.cpp src/iio_adc.cpp src/replay_backend.cpp)
pkg_check_modules(GPIOD QUIET IMPORTED_TARGET libgpiod)
if(GPIOD_FOUND)
  list(APPEND _motor_backend_sources src/gpiod_line.cpp)
  set(_motor_gpiod PkgConfig::GPIOD)
else()
  list(APPEND _motor_backend_sources src/gpiod_missing.cpp)
  set(_motor_gpiod)
endif()
sigtrack_add_module_part(motor backends SOURCES ${_motor_backend_sources}
  DEPS sigtrack::motor_plant sigtrack::eventlog sigtrack::config
  PRIVATE_DEPS ${_motor_gpiod})
