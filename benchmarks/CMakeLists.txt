# Google Benchmark micro-benchmarks, one executable per module: bench_<module>.cpp is built
# when it exists and the module's target does. Run e.g.
#   build/bin/bench_density --benchmark_format=json --benchmark_out=bench_density.json
foreach(module core density cloud objects hand sim learn infer optimizers)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_${module}.cpp AND TARGET basin::${module})
    add_executable(bench_${module} bench_${module}.cpp)
    target_link_libraries(bench_${module} PRIVATE basin::${module} benchmark::benchmark benchmark::benchmark_main)
    set_target_properties(bench_${module} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  endif()
endforeach()
# bench_infer and bench_collision learn their models from the teacher's targets
# (bench_models.hpp, tests/infer/synthetic_models.hpp), which is basin::sim; inference
# itself does not link the simulator.
if(TARGET bench_infer)
  target_link_libraries(bench_infer PRIVATE basin::sim)
endif()

# The collision expert's query, basin's PointGrid against FCL side by side
# (docs/collision-expert.md). FCL is linked to this benchmark only, privately.
if(TARGET basin::infer)
  add_executable(bench_collision bench_collision.cpp)
  target_link_libraries(bench_collision PRIVATE basin::infer basin::sim fcl benchmark::benchmark benchmark::benchmark_main)
  set_target_properties(bench_collision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

# A measurement program (not Google Benchmark): why the proxy's verdict differs from the
# object's, on the plans a reproduce run kept (proxy_factorial.cpp's header).
if(TARGET basin::eval)
  add_executable(proxy_factorial proxy_factorial.cpp)
  target_link_libraries(proxy_factorial PRIVATE basin::eval)
  set_target_properties(proxy_factorial PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
