# The plotting scripts run on generated traces. They use Debian's python3 and its
# python3-matplotlib (scripts/install-deps), not whichever python3 is first on PATH.
find_program(BASIN_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(BASIN_DEBIAN_PYTHON)
  add_test(NAME paper.plot_traces
    COMMAND ${BASIN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_traces.py ${PROJECT_SOURCE_DIR}/paper/scripts/plot-traces)
  set_tests_properties(paper.plot_traces PROPERTIES LABELS paper TIMEOUT 120)
endif()
if(BASIN_DEBIAN_PYTHON)
  add_test(NAME paper.make_report
    COMMAND ${BASIN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_make_report.py ${PROJECT_SOURCE_DIR}/paper/scripts/make-report)
  set_tests_properties(paper.make_report PROPERTIES LABELS paper TIMEOUT 300)
endif()
if(BASIN_DEBIAN_PYTHON)
  add_test(NAME paper.render_grasps
    COMMAND ${BASIN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_render_grasps.py ${PROJECT_SOURCE_DIR}/paper/scripts/render-grasps)
  set_tests_properties(paper.render_grasps PROPERTIES LABELS paper TIMEOUT 120)
endif()
if(BASIN_DEBIAN_PYTHON)
  add_test(NAME paper.merge_bench
    COMMAND ${BASIN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_merge_bench.py ${PROJECT_SOURCE_DIR}/paper/scripts/merge-bench)
  set_tests_properties(paper.merge_bench PROPERTIES LABELS paper TIMEOUT 120)
endif()
if(BASIN_DEBIAN_PYTHON)
  add_test(NAME paper.compare_runs
    COMMAND ${BASIN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_compare_runs.py ${PROJECT_SOURCE_DIR}/paper/scripts/compare-runs)
  set_tests_properties(paper.compare_runs PROPERTIES LABELS paper TIMEOUT 120)
endif()
if(BASIN_DEBIAN_PYTHON)
  add_test(NAME paper.audit_rules
    COMMAND ${BASIN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_audit_rules.py ${PROJECT_SOURCE_DIR}/paper/scripts/audit-rules)
  set_tests_properties(paper.audit_rules PROPERTIES LABELS paper TIMEOUT 120)
endif()
if(BASIN_DEBIAN_PYTHON)
  add_test(NAME paper.report_gap
    COMMAND ${BASIN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_report_gap.py ${PROJECT_SOURCE_DIR}/paper/scripts/make-report)
  set_tests_properties(paper.report_gap PROPERTIES LABELS paper TIMEOUT 120)
endif()
if(BASIN_DEBIAN_PYTHON)
  add_test(NAME paper.proxy_factorial
    COMMAND ${BASIN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_proxy_factorial.py ${PROJECT_SOURCE_DIR}/paper/scripts/proxy-factorial)
  set_tests_properties(paper.proxy_factorial PROPERTIES LABELS paper TIMEOUT 120)
endif()
if(BASIN_DEBIAN_PYTHON)
  add_test(NAME paper.basin_stats
    COMMAND ${BASIN_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_basin_stats.py ${PROJECT_SOURCE_DIR}/paper/scripts)
  set_tests_properties(paper.basin_stats PROPERTIES LABELS paper TIMEOUT 120)
endif()
