# The host harness: CPU rendering of every renderer, scenes, the CLI.
add_library(octbench_harness STATIC cpu_render.cpp scenes.cpp)
target_link_libraries(octbench_harness PUBLIC octbench_io octbench_core Threads::Threads)
target_compile_options(octbench_harness PRIVATE ${OCTBENCH_WARNINGS})

add_executable(octbench main.cpp)
target_link_libraries(octbench PRIVATE octbench_harness CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(octbench PRIVATE ${OCTBENCH_WARNINGS})
