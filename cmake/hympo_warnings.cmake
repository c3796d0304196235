# hympo_target_defaults(<target>): warnings, -Werror (when asked), sanitizers and tuning flags for
# hympo's own tests, examples and benchmarks. Never applied to the INTERFACE target, so projects
# that consume hympo keep their own flags.
function(hympo_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off)
  if(HYMPO_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(HYMPO_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
  if(HYMPO_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${HYMPO_SANITIZE} -fno-sanitize-recover=all
                                             -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=${HYMPO_SANITIZE})
  endif()
endfunction()
