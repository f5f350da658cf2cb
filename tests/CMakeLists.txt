find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE PGACCS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(pgaccs_tests ${PGACCS_TEST_SOURCES})
target_compile_options(pgaccs_tests PRIVATE ${PGACCS_WARNINGS})
target_include_directories(pgaccs_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pgaccs_tests PRIVATE pgaccs_core GTest::gtest_main)
target_compile_definitions(pgaccs_tests PRIVATE PGACCS_CLI_PATH="$<TARGET_FILE:pgaccs>")
add_dependencies(pgaccs_tests pgaccs)
gtest_discover_tests(pgaccs_tests DISCOVERY_TIMEOUT 60)

# The step loop must not allocate: its own binary, since it replaces the global operator new.
add_executable(pgaccs_alloc_test ${CMAKE_CURRENT_SOURCE_DIR}/alloc/step_alloc.cpp)
target_compile_options(pgaccs_alloc_test PRIVATE ${PGACCS_WARNINGS})
target_link_libraries(pgaccs_alloc_test PRIVATE pgaccs_core GTest::gtest_main)
gtest_discover_tests(pgaccs_alloc_test)

# `pgaccs validate` as a user runs it (docs/validation.md). The cars that meet the goal today are
# held to it (5 % on each point, 3 % mean absolute error); the whole library is held to its
# present misses, so that none grows unseen.
add_test(NAME validate_goal_cars
         COMMAND pgaccs validate --check --quiet --force --out ${CMAKE_CURRENT_BINARY_DIR}/validate_goal
                 --vehicle nissan_leaf_40kwh_2022 --vehicle ford_mach_e_rwd_2022 --vehicle mini_cooper_se_2022)
add_test(NAME validate_whole_library
         COMMAND pgaccs validate --check --quiet --force --out ${CMAKE_CURRENT_BINARY_DIR}/validate_all
                 --max-error 12 --max-mean-abs-error 4.5)

# Every EV configuration of the EPA 2022 list that the format can express, built by one recipe from
# the list alone (tools/make_epa_fleet.py, docs/validation.md "The whole EPA list"), held to its
# present misses like the library.
add_test(NAME validate_epa_fleet
         COMMAND pgaccs validate --check --quiet --force --out ${CMAKE_CURRENT_BINARY_DIR}/validate_fleet
                 --reference ${PROJECT_SOURCE_DIR}/data/validation/epa_2022_fleet/reference.csv
                 --vehicles-dir ${PROJECT_SOURCE_DIR}/data/validation/epa_2022_fleet
                 --max-error 34 --max-mean-abs-error 8.5)

# SIGKILL at random moments leaves nothing or complete files (tests/kill/kill_test.py).
add_test(NAME kill_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/kill/kill_test.py $<TARGET_FILE:pgaccs> 8)
