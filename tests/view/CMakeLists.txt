# The replay pages in a real browser (docs/replay.md): headless Chromium driven by puppeteer-core
# (web/package-lock.json) opens the pages of runs of four models and of the three commands that
# write them (web/test/view_test.mjs), and three broken pages must fail it
# (web/test/broken_pages.mjs). Labelled browser and slow (not in the sanitizer build's suite).
set(WEB ${PROJECT_SOURCE_DIR}/web)
set(RUNS ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(VIEW_TEST ${UNDERACT_NODE} ${WEB}/test/view_test.mjs)
add_test(NAME view.runs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_runs.sh $<TARGET_FILE:underact_cli> ${PROJECT_SOURCE_DIR}/examples ${RUNS})
set_tests_properties(view.runs PROPERTIES FIXTURES_SETUP view_runs LABELS "browser;slow")
# view_page(RUN [--bodies A,B] [--lines C,D]): the page of RUN; the bodies and lines its model
# file declares, named here from the file, must be in the scene
function(view_page run)
  add_test(NAME view.page_${run} COMMAND ${VIEW_TEST} ${RUNS}/${run} ${ARGN})
  set_tests_properties(view.page_${run} PROPERTIES FIXTURES_REQUIRED view_runs LABELS "browser;slow"
    ENVIRONMENT CHROMIUM=${UNDERACT_CHROMIUM} TIMEOUT 300)
endfunction()
view_page(planar --bodies SU --lines F1,F2,F3)
view_page(rectangle --bodies SU --lines T0,T1,T2,T3,L1)
view_page(quadrotor --bodies Q --lines link)
view_page(quadrotor_inverse --bodies Q --lines link)
view_page(chain --lines k12,k23)
view_page(open --bodies SU --lines F1,F2,F3)
add_test(NAME view.broken_pages_fail COMMAND ${UNDERACT_NODE} ${WEB}/test/broken_pages.mjs ${RUNS}/planar)
set_tests_properties(view.broken_pages_fail PROPERTIES FIXTURES_REQUIRED view_runs LABELS "browser;slow"
  ENVIRONMENT CHROMIUM=${UNDERACT_CHROMIUM} TIMEOUT 300)
