# transport: see common/include/sigtrack/transport/
