# balance: the multi-contact CoM balance region (real-time library, no dependency on our
# other folders).
add_library(balance
  src/problem.cpp
  src/lp_solver.cpp
)
target_include_directories(balance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(balance PUBLIC Eigen3::Eigen)
rt_target_options(balance)

if(BALANCE_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
