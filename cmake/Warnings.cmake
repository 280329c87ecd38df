# Warnings for our own targets only; third-party headers come in as SYSTEM includes.
function(gesturegen_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
endfunction()
