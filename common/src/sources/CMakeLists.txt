# sources: see common/include/sigtrack/sources/
