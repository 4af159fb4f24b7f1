# Benchmarks are run by hand (tests/bench/README.md); ctest only checks that the generators work
# at small sizes, with no timing goal.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME bench.frontend_scaling_smoke
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/frontend_scaling.py
                 --lbrm $<TARGET_FILE:lbrm> --smoke)
set_tests_properties(bench.frontend_scaling_smoke PROPERTIES LABELS bench TIMEOUT 120)
add_test(NAME bench.reduce_scaling_smoke
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/reduce_scaling.py
                 --lbrm $<TARGET_FILE:lbrm> --smoke)
set_tests_properties(bench.reduce_scaling_smoke PROPERTIES LABELS bench TIMEOUT 300)

# Compiled residual vs hand-written C++ (residual_eval.py): the peer is compiled with -O2.
add_executable(residual_eval_bench residual_eval_bench.cpp residual_eval_hand.cpp)
target_link_libraries(residual_eval_bench PRIVATE lbrm_eval)
set_source_files_properties(residual_eval_hand.cpp PROPERTIES COMPILE_OPTIONS "-O2")
add_test(NAME bench.residual_eval_smoke
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/residual_eval.py
                 --bench $<TARGET_FILE:residual_eval_bench> --smoke)
set_tests_properties(bench.residual_eval_smoke PROPERTIES LABELS bench TIMEOUT 120)

# `lbrm run` vs the same robot model by hand against SUNDIALS IDA (sim_speed.py): the peer is
# compiled with -O2 like residual_eval's.
add_executable(sim_speed_peer sim_speed_peer.cpp sim_speed_peer_model.cpp sim_speed_peer_rigid.cpp)
target_link_libraries(sim_speed_peer PRIVATE SUNDIALS::ida_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
set_source_files_properties(sim_speed_peer.cpp sim_speed_peer_model.cpp sim_speed_peer_rigid.cpp PROPERTIES COMPILE_OPTIONS "-O2")
find_program(LBRM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, with scipy
add_test(NAME bench.sim_speed_smoke
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sim_speed.py --lbrm $<TARGET_FILE:lbrm>
                 --peer $<TARGET_FILE:sim_speed_peer> --smoke)
set_tests_properties(bench.sim_speed_smoke PROPERTIES LABELS bench TIMEOUT 120)

# Hand-coded rigid-body dynamics of a 7-DOF arm (RNEA, ABA with Eigen), the peer of the arm's
# residual evaluation; compiled with -O2 like the others. With KDL (liborocos-kdl-dev) its check
# also compares with KDL's solvers and its timing mode times them too.
add_executable(robot_dynamics_peer robot_dynamics_peer.cpp robot_dynamics_peer_algorithms.cpp)
target_include_directories(robot_dynamics_peer PRIVATE ${PROJECT_SOURCE_DIR}/tests/robot)
target_link_libraries(robot_dynamics_peer PRIVATE Eigen3::Eigen)
set_source_files_properties(robot_dynamics_peer.cpp robot_dynamics_peer_algorithms.cpp PROPERTIES COMPILE_OPTIONS "-O2")
find_package(orocos_kdl CONFIG QUIET)
if(orocos_kdl_FOUND)
    target_compile_definitions(robot_dynamics_peer PRIVATE LBRM_HAVE_KDL)
    target_include_directories(robot_dynamics_peer PRIVATE ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(robot_dynamics_peer PRIVATE ${orocos_kdl_LIBRARIES})
endif()
add_test(NAME bench.robot_dynamics_peer_check
         COMMAND robot_dynamics_peer --check ${CMAKE_BINARY_DIR}/tests/robot/iiwa14.chain
                 ${CMAKE_BINARY_DIR}/tests/robot/gen3.chain)
set_tests_properties(bench.robot_dynamics_peer_check PROPERTIES LABELS bench TIMEOUT 60
                     FIXTURES_REQUIRED robot_chains)

# KDL's position IK (NR_JL as TRAC-IK's benchmark loops it, with and without random restarts,
# and LMA) on the IK benchmark's target sets (ik_targets.hpp), the peer of lbrm's IK (issue 6;
# ik_bench.py). The smoke case checks the harness on 20 iiwa targets, not the time.
if(orocos_kdl_FOUND)
    add_executable(ik_peer ik_peer.cpp)
    target_include_directories(ik_peer PRIVATE ${PROJECT_SOURCE_DIR}/tests/robot
                               ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(ik_peer PRIVATE ${orocos_kdl_LIBRARIES} Eigen3::Eigen)
    set_source_files_properties(ik_peer.cpp PROPERTIES COMPILE_OPTIONS "-O2")
    add_test(NAME bench.ik_peer_smoke
             COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/ik_bench.py
                     --peer $<TARGET_FILE:ik_peer> --robots ${PROJECT_SOURCE_DIR}/../shared/robots
                     --smoke --workdir ${CMAKE_CURRENT_BINARY_DIR}/ik_bench)
    set_tests_properties(bench.ik_peer_smoke PROPERTIES LABELS bench TIMEOUT 120)
    # lbrm's own IK (lbrm ik --sample, lagrange and passive, --backend vm) on the peer's targets
    # for the iiwa and the Panda (checked equal to 1e-12): results against the URDF's kinematics,
    # success floors, a bit-identical second run, iteration bounds, the unreachable set's lower
    # bound; no time (about 70 s).
    add_test(NAME bench.ik_smoke
             COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/ik_bench.py
                     --peer $<TARGET_FILE:ik_peer> --lbrm $<TARGET_FILE:lbrm>
                     --robots ${PROJECT_SOURCE_DIR}/../shared/robots
                     --smoke --workdir ${CMAKE_CURRENT_BINARY_DIR}/ik_smoke)
    set_tests_properties(bench.ik_smoke PROPERTIES LABELS bench TIMEOUT 300)
endif()

# The 7-DOF LBR 3 example (examples/lbr3/Lbr3Symmetric.lbr: motors, elastic gears, controllers):
# real-time factor of `lbrm run`, and its residual evaluation against the hand-coded RNEA of the
# same arm (lbr3_rtf.py; lbr3_rtf_bench compiled with -O2 like the peers). The smoke case checks
# correctness only: the arm's joint torques at rest equal the peer's gravity torques.
add_executable(lbr3_rtf_bench lbr3_rtf_bench.cpp robot_dynamics_peer_algorithms.cpp)
target_include_directories(lbr3_rtf_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/robot)
target_link_libraries(lbr3_rtf_bench PRIVATE lbrm_cli Eigen3::Eigen)
set_source_files_properties(lbr3_rtf_bench.cpp PROPERTIES COMPILE_OPTIONS "-O2")
add_test(NAME bench.lbr3_rtf_smoke
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lbr3_rtf.py --lbrm $<TARGET_FILE:lbrm>
                 --bench $<TARGET_FILE:lbr3_rtf_bench> --smoke)
set_tests_properties(bench.lbr3_rtf_smoke PROPERTIES LABELS bench TIMEOUT 300)

# MSL's RobotR3.FullRobot (examples/robotr3) beside Dymola's logged integration time
# (fullrobot_bench.py); the smoke run checks states, end time, steps and the final joint angles.
add_test(NAME bench.fullrobot_smoke
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fullrobot_bench.py --lbrm $<TARGET_FILE:lbrm> --smoke)
set_tests_properties(bench.fullrobot_smoke PROPERTIES LABELS bench TIMEOUT 300)
