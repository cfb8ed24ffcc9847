# sigtrack::sanitizers: ASan + UBSan when SIGTRACK_SANITIZE is on; linked by every project target.
add_library(sigtrack_sanitizers INTERFACE)
if(SIGTRACK_SANITIZE)
  target_compile_options(sigtrack_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(sigtrack_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
add_library(sigtrack::sanitizers ALIAS sigtrack_sanitizers)

# sigtrack_project_target(<target>): warnings + sanitizers for a target of ours.
function(sigtrack_project_target target)
  target_link_libraries(${target} PRIVATE sigtrack::warnings sigtrack::sanitizers)
endfunction()
