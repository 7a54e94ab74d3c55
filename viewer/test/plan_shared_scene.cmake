# Plans a scene of the shared benchmark data with `fcplan plan` for the viewer's browser test (the
# README's picture of the Pipe scene comes from it). Run by ctest as
#   cmake -DCLI=fcplan -DSHARED=DIR -DSCENE=scenes/pipe.pcd -DCONFIG=configs/pipe.yaml -DOUT=DIR
#         [-DSET="key=value;key=value"] -P plan_shared_scene.cmake
# The data lives in ../shared beside the checkout (or $FCPLAN_SHARED, as tests/test_support.hpp
# reads it): when it is missing this FAILS, loudly, with the same message as require_shared(); it
# never skips.
foreach(var CLI SHARED SCENE CONFIG OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "plan_shared_scene.cmake: -D${var}=... is missing")
  endif()
endforeach()
if(DEFINED ENV{FCPLAN_SHARED})
  set(SHARED "$ENV{FCPLAN_SHARED}")
endif()
set(cloud "${SHARED}/${SCENE}")
if(NOT EXISTS "${cloud}")
  message(FATAL_ERROR "MISSING shared data: ${cloud} (tests read the benchmark data from ../shared "
    "beside the checkout, or $FCPLAN_SHARED)")
endif()

file(REAL_PATH "${cloud}" cloud)  # "/work/shared/...", not ".../fcplan/../shared/...", in the page's title
set(args plan "${cloud}" -c "${CONFIG}" --out "${OUT}")
foreach(s IN LISTS SET)
  list(APPEND args --set "${s}")
endforeach()
file(REMOVE_RECURSE "${OUT}")
string(TIMESTAMP t0 "%s")
execute_process(COMMAND "${CLI}" ${args} RESULT_VARIABLE rc)
string(TIMESTAMP t1 "%s")
math(EXPR seconds "${t1} - ${t0}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fcplan ${args} failed (${rc})")
endif()
if(NOT EXISTS "${OUT}/view.html")
  message(FATAL_ERROR "fcplan plan wrote no ${OUT}/view.html")
endif()
message(STATUS "planned ${SCENE} into ${OUT} in ${seconds} s")
