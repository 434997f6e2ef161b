# Compile flags in one place. Real-time targets (everything that can run in the control step)
# get rt_target_options(); tools and tests get tool_target_options() (exceptions allowed).
set(BALANCE_WARNINGS -Wall -Wextra -Werror -Wshadow -Wdouble-promotion -Wconversion
    -Wno-sign-conversion)

function(rt_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE ${BALANCE_WARNINGS} -fno-exceptions -fno-rtti)
  # Eigen must never allocate behind our back in real-time code.
  target_compile_definitions(${target} PUBLIC EIGEN_NO_AUTOMATIC_RESIZING)
endfunction()

function(tool_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE ${BALANCE_WARNINGS})
endfunction()
