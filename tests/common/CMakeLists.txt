foreach(area wire clock config transport sources eventlog node tools geometry)
  add_subdirectory(${area})
endforeach()
