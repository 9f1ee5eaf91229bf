# SPDX-License-Identifier: MIT
lesdem_add_bench(lesdem_bench_coupling SMOKE "/1000$|/small$" SOURCES bench_coupling.cpp)
# Accuracy vs cost study (not a benchmark): markdown tables + CSV, run by scripts/accuracy-cost.
add_executable(lesdem_study_coupling_accuracy study_coupling_accuracy.cpp)
target_link_libraries(lesdem_study_coupling_accuracy PRIVATE lesdem::lesdem lesdem_warnings)
# The cost of each optional effect on one coupled interval (ratios to the base scene).
lesdem_add_bench(lesdem_bench_effects SMOKE "base" SOURCES bench_effects.cpp)
# One coupled interval of the barchan scene (presets::PaperBarchan) on the reduced and the
# paper grid, with its phase split and rebuild counters; ctest runs the reduced one once.
lesdem_add_bench(lesdem_bench_barchan SMOKE "reduced" SOURCES bench_barchan.cpp)
