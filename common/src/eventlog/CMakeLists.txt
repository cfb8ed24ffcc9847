# eventlog: see common/include/sigtrack/eventlog/
