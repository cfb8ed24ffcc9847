foreach(area wire clock config transport sources eventlog node tools)
  add_subdirectory(${area})
endforeach()
