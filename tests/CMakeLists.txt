find_package(GTest REQUIRED)
include(GoogleTest)

# No paths are baked in: tests find tests/data under repositoryRoot() and the
# shared datasets through dataDirectory() (harness/data_dir.h: $OCTBENCH_DATA,
# else ../shared/data beside the repository), at run time; when the shared
# datasets are absent the tests that need them say so and skip.
function(octbench_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE octbench_harness GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${OCTBENCH_WARNINGS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(t io_test isosurface_test octree_test grid_test render_test variants_test golden_test cell_mask_test
        probe_report_test beam_test)
  octbench_add_test(${t} ${t}.cpp)
endforeach()
# verify traces through Session (harness/check/verify.h).
target_link_libraries(variants_test PRIVATE octbench_app)
target_link_libraries(cell_mask_test PRIVATE octbench_app)
octbench_add_test(resample_test resample_test.cpp)
# Kernel specialisation (issue 10): specialised images equal the generic ones.
octbench_add_test(spec_test spec_test.cpp)
# Cooperative slow rays (issue 26): shared images equal the plain ones.
octbench_add_test(coop_test coop_test.cpp)
# The launch timeline's summary (issue 9: per-warp spans against the frame).
octbench_add_test(tile_times_test tile_times_test.cpp)

# The harness' shared pieces (registry, options, results, data directory).
octbench_add_test(harness_test harness_test.cpp)
target_link_libraries(harness_test PRIVATE octbench_app)
octbench_add_test(row_keys_test row_keys_test.cpp)
target_link_libraries(row_keys_test PRIVATE octbench_app)

# GPU against CPU (skips without a GPU); only where the CUDA side is built.
if(OCTBENCH_HAVE_CUDA)
  octbench_add_test(gpu_render_test gpu_render_test.cpp)
  target_link_libraries(gpu_render_test PRIVATE octbench_gpu octbench_app)
  # Whether the kernels contract a*b+c into FMA (gpu/CMakeLists.txt): the cooperative images are
  # then held to the agreement criterion instead of bit identity.
  target_compile_definitions(gpu_render_test PRIVATE OCTBENCH_CUDA_FMAD=$<BOOL:${OCTBENCH_CUDA_FMAD}>)
endif()

# The CUDA architectures chosen at configure time (issue 27,
# cmake/cuda_arch.cmake) with fake nvidia-smi/nvcc programs; no GPU, nvcc or
# build needed, so it runs in every build.
add_test(NAME cuda_arch COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
         -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cuda_arch_test -P ${CMAKE_CURRENT_SOURCE_DIR}/cuda_arch_test.cmake)

# Whole-program checks of the octbench binary.
# scripts/study.sh (issue 27): options, dry run, and resuming through a fake octbench-bench.
add_test(NAME study_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_cli_test.sh)
add_test(NAME sweep_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_resume_test.sh $<TARGET_FILE:octbench>)
add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:octbench>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Ground truth (issue #12): the brute-force caster against the reference, and
# the stability registry's stiff and extreme cases (harness/check/stability.h)
# through every exact renderer; `octbench stability` on the command line.
octbench_add_test(ground_truth_test ground_truth_test.cpp)
octbench_add_test(stability_test stability_test.cpp)
target_link_libraries(stability_test PRIVATE octbench_app)  # the device path over Session
# Fixed-step marching, the double CPU path and the error metrics (issue #12).
octbench_add_test(march_test march_test.cpp)
add_test(NAME error_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/error_cli_test.sh $<TARGET_FILE:octbench>)
add_test(NAME stability_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stability_cli_test.sh $<TARGET_FILE:octbench>)

# The thesis reproduction (issue #11): the occupancy model against chapter 3's
# figures, and the tables/plots/claims regenerated from results/ (standard
# library only; plots need Debian's python3-matplotlib under /usr/bin/python3).
add_test(NAME occupancy_model COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/occupancy_test.py)
add_test(NAME thesis_tables COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/thesis_tables_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# claims.md's section beyond the thesis (analysis/thesis/beyond.py, issue 32 item 4).
add_test(NAME thesis_beyond COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/thesis_beyond_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME spec_tables COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/spec_tables_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The one reader of bench JSON (analysis/octbench_results.py): axes and records of representative files.
add_test(NAME octbench_results COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/octbench_results_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME error_plot COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/error_plot_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME ncu_summary COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ncu_summary_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME ncu_volumes COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ncu_volumes_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# analysis/sass_profile.py (issue 31 item 3): the per-instruction profile of a timed kernel.
add_test(NAME sass_profile COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sass_profile_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME compare_runs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# analysis/renderer_table.py (issue 31 item 4): every renderer, masks off and on, side by side.
add_test(NAME renderer_table COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/renderer_table_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME scaling COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scaling_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# analysis/cards.py (issue 33 item 5): every card beside the others, and results/cards.md regenerable.
add_test(NAME cards COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cards_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME tile_map COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tile_map_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# --renderer auto (issue 10): the calibration's rules and choice
# (harness/auto/auto_select.h), and `render --renderer auto --stats` end to end.
octbench_add_test(auto_select_test auto_select_test.cpp)
target_link_libraries(auto_select_test PRIVATE octbench_app)
add_test(NAME auto_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/auto_cli_test.sh $<TARGET_FILE:octbench>)

# octbench steps and the warp model over it (issue 9)
add_test(NAME steps_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/steps_cli_test.sh $<TARGET_FILE:octbench>
         ${PROJECT_SOURCE_DIR}/analysis/warp_model.py)
add_test(NAME warp_model COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/warp_model_test.py
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
