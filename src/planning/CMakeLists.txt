# Candidate path functions and the cost of Eq. 10 (Algorithm 1 Lines 5-8).
add_library(rb5_planning candidate_planner.cpp)
add_library(rb5::planning ALIAS rb5_planning)
target_link_libraries(rb5_planning PUBLIC rb5::common rb5::path PRIVATE rb5::options)
