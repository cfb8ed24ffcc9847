# clock: see common/include/sigtrack/clock/
