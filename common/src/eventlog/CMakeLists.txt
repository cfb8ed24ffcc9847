# eventlog: see common/include/sigtrack/eventlog/
# Binary (.siglog) and JSON-lines (.jsonl) event logs for recording, replay and offline tools.
find_package(ZLIB REQUIRED)  # payload CRC-32
sigtrack_add_area(eventlog
  SOURCES event_log.cpp io.cpp records.cpp siglog.cpp jsonl.cpp motor_log.cpp
  DEPS sigtrack::wire sigtrack::clock
  PRIVATE_DEPS Boost::headers fmt::fmt ZLIB::ZLIB)
