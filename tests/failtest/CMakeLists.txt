# SPDX-License-Identifier: MIT
# Must-not-compile tests (Eigen failtest / fmt compile-error-test): each snippet is compiled
# with -fsyntax-only and passes only if the compiler prints the library's own message.
get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
function(lesdem_failtest name regex)
  add_test(NAME failtest.${name}
           COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include -I${_eigen_inc}
                   ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  set_tests_properties(failtest.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}" LABELS failtest)
endfunction()
lesdem_failtest(duplicate_force "a force is listed more than once")
lesdem_failtest(two_drags "more than one Drag")
lesdem_failtest(with_force_twice "a force is listed more than once")
lesdem_failtest(not_a_force "every entry must model FluidForce.*|not_a_fluid_force<int>")
lesdem_failtest(drag_not_a_closure "Closure must model DragClosure")
lesdem_failtest(bad_void_fraction "VoidFraction must model VoidFractionMethod")
lesdem_failtest(coupling_without_grains "a coupling needs both a fluid and grains")
lesdem_failtest(dem_not_a_contact_law "Contact must model ContactLaw")
lesdem_failtest(dem_rolling_without_rotation "rolling resistance needs rotation::Free")
lesdem_failtest(fluid_not_an_sgs "Sgs must model SubgridModel")
lesdem_failtest(parallel_not_a_communicator "Comm must model parallel::Communicator")
lesdem_failtest(grid_not_a_stretching "Stretching must model GridStretching|must model GridStretching")
# The control: the same kind of snippet, valid, compiles silently.
add_test(NAME failtest.control_ok
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include -I${_eigen_inc}
                 ${CMAKE_CURRENT_SOURCE_DIR}/control_ok.cpp)
set_tests_properties(failtest.control_ok PROPERTIES LABELS failtest)
