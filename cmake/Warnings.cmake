# Warnings are errors on the project's own targets only (never on third-party headers,
# which are included as SYSTEM through their imported targets).
function(mcpl_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual
                                           -Wnull-dereference -Werror)
endfunction()
