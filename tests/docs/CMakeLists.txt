# The user documentation (README.md, CHANGELOG.md, docs/) holds no work-log references and no dead relative
# links; the second test plants one problem at a time in small trees to show the check can fail.
add_test(NAME docs.no_work_log_and_live_links
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.sh ${PROJECT_SOURCE_DIR})
add_test(NAME docs.check_catches_planted_problems
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_docs_selftest.sh ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.sh
                 ${CMAKE_CURRENT_BINARY_DIR}/selftest)
set_tests_properties(docs.no_work_log_and_live_links docs.check_catches_planted_problems
                     PROPERTIES LABELS unit TIMEOUT 60)
