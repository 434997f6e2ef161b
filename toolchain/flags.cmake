# Compile flags in one place. Real-time targets (everything that can run in the control step)
# get rt_target_options(); tools and tests get tool_target_options() (exceptions allowed).
# Only cxx_std_20 is PUBLIC (the headers need C++20): the warnings, -Werror, -fno-exceptions
# and -fno-rtti are PRIVATE, never imposed on a consumer of the installed package.
set(BALANCE_WARNINGS -Wall -Wextra -Werror -Wshadow -Wdouble-promotion -Wconversion
    -Wno-sign-conversion)

function(rt_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE ${BALANCE_WARNINGS} -fno-exceptions -fno-rtti)
  # Eigen must never allocate behind our back in real-time code: an assignment to a non-empty
  # matrix of another size asserts instead of resizing (Debug builds; no effect with NDEBUG, no
  # effect on layout). PRIVATE: it changes the behaviour of the consumer's own Eigen code, so it
  # is not imposed on the package's users (the tests add it themselves, tests/CMakeLists.txt).
  target_compile_definitions(${target} PRIVATE EIGEN_NO_AUTOMATIC_RESIZING)
endfunction()

function(tool_target_options target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE ${BALANCE_WARNINGS})
endfunction()
