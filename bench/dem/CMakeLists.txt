# SPDX-License-Identifier: MIT
lesdem_add_bench(lesdem_bench_dem SMOKE "/1000/" SOURCES bench_dem.cpp)
# Accuracy vs cost study (not a benchmark): markdown table + dem_accuracy.csv.
add_executable(lesdem_study_dem_accuracy study_dem_accuracy.cpp)
target_link_libraries(lesdem_study_dem_accuracy PRIVATE lesdem::lesdem lesdem_warnings)
# Study (not a benchmark): a packed floor patch pushed along a smooth floor, the probe of
# docs/barchan-experiments.md (floor rolling resistance); prints a markdown table (seconds).
add_executable(lesdem_study_floor_patch study_floor_patch.cpp)
target_link_libraries(lesdem_study_floor_patch PRIVATE lesdem::lesdem lesdem_warnings)
