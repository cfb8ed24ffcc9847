# config: see common/include/sigtrack/config/
