# Injected clocks and clock synchronisation with the time master.
sigtrack_add_area(clock SOURCES steady_clock.cpp DEPS Threads::Threads)
