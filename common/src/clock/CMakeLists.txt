# Injected clocks and clock synchronisation with the time master.
sigtrack_add_area(clock SOURCES steady_clock.cpp skewed_clock.cpp clock_sync.cpp DEPS Threads::Threads)
