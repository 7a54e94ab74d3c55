# The viewer's browser tests (issue 8): a C++ program writes the view.html of a synthetic plan, then
# viewer/test/run.mjs opens it in Debian's chromium through playwright-core with software WebGL.
# A missing chromium FAILS the test with the fix (scripts/setup.sh); it never skips.
add_executable(fcplan_view_fixture test/make_fixture.cpp)
target_link_libraries(fcplan_view_fixture PRIVATE fcplan fcplan_io)
target_compile_options(fcplan_view_fixture PRIVATE ${FCPLAN_WARNINGS})

set(out ${CMAKE_CURRENT_BINARY_DIR}/test)
# The tower at the default spacing (~6,000 points) for the checks, and at 7 cm (~75,000 points, the
# size of the Pipe scene) for the time to open.
add_test(NAME viewer.fixture COMMAND fcplan_view_fixture ${out}/tower.html)
add_test(NAME viewer.fixture_large COMMAND fcplan_view_fixture ${out}/tower-large.html --spacing 0.07)
add_test(NAME viewer.fixture_sorties COMMAND fcplan_view_fixture ${out}/tower-sorties.html --sorties)
set_tests_properties(viewer.fixture viewer.fixture_large viewer.fixture_sorties PROPERTIES FIXTURES_SETUP viewer_html)

# A real plan: the Pipe scene of the shared benchmark data with its preset, through `fcplan plan`
# (view.html with everything a plan folder holds). Missing ../shared data skips this test and the
# browser test that needs it (each with one line naming the file), or fails them under CI=true.
if(FCPLAN_BUILD_APPS)
  add_test(NAME viewer.pipe_plan
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:fcplan_cli> -DSHARED=${FCPLAN_SHARED_DIR}
            -DSCENE=scenes/pipe.pcd -DCONFIG=${PROJECT_SOURCE_DIR}/configs/pipe.yaml -DOUT=${out}/pipe-plan
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test/plan_shared_scene.cmake)
  set_tests_properties(viewer.pipe_plan PROPERTIES FIXTURES_SETUP viewer_pipe TIMEOUT 600
                       SKIP_REGULAR_EXPRESSION "FCPLAN_SKIP")
endif()

if(FCPLAN_BUILD_VIEWER)
  add_test(NAME viewer.browser
    COMMAND ${FCPLAN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/run.mjs ${out}/tower.html
            --large ${out}/tower-large.html --shots ${out}/shots)
  set_tests_properties(viewer.browser PROPERTIES FIXTURES_REQUIRED viewer_html TIMEOUT 300)
  # A plan of two sorties on one timeline (issue 22).
  add_test(NAME viewer.browser_sorties
    COMMAND ${FCPLAN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/sorties.mjs ${out}/tower-sorties.html)
  set_tests_properties(viewer.browser_sorties PROPERTIES FIXTURES_REQUIRED viewer_html TIMEOUT 300
                       RESOURCE_LOCK viewer_browser)
  # The same checks on the Pipe plan, and the README's picture of it, 420 s into its 788 s flight
  # (docs/pipe-view.png is a copy of pipe.png; docs/viewer.md says how to regenerate it).
  if(FCPLAN_BUILD_APPS)
    add_test(NAME viewer.browser_pipe
      COMMAND ${CMAKE_COMMAND} -DPLAN=${out}/pipe-plan -P ${CMAKE_CURRENT_SOURCE_DIR}/test/browser_if_planned.cmake --
              ${FCPLAN_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/run.mjs ${out}/pipe-plan/view.html
              --shots ${out}/shots-pipe --picture ${out}/pipe.png --picture-time 420)
    # Software WebGL takes both cores: one browser at a time.
    set_tests_properties(viewer.browser_pipe PROPERTIES FIXTURES_REQUIRED viewer_pipe TIMEOUT 300
                         RESOURCE_LOCK viewer_browser SKIP_REGULAR_EXPRESSION "FCPLAN_SKIP")
    set_tests_properties(viewer.browser PROPERTIES RESOURCE_LOCK viewer_browser)
    # The browser tests and the plan they wait for are the longest chain of the suite (a minute or
    # more each): a fresh build's first ctest (no timings recorded yet) starts them first.
    set_tests_properties(viewer.pipe_plan viewer.browser viewer.browser_pipe PROPERTIES COST 1000)
  endif()
endif()
